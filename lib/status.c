/* Status texts.  Each names the rule that was broken, so a tool can print
 * "file: text" and the user knows what to fix.  The texts live beside the
 * codes in BT_STATUS_LIST (include/boomtab.h), so a code cannot be added
 * without its text. */
#include "boomtab.h"

#define BTI_STATUS_CASE(name, value, text) \
  case name:                               \
    return text;

const char *bt_strerror(int status) {
  switch (status) {
    BT_STATUS_LIST(BTI_STATUS_CASE)
    default:
      return "unknown boomtab status";
  }
}
