/* Status texts.  Each names the rule that was broken, so a tool can print
 * "file: text" and the user knows what to fix.  The texts live beside the
 * codes in BT_STATUS_LIST (include/boomtab.h), so a code cannot be added
 * without its text. */
#include "boomtab.h"

/* The codes and their texts as two arrays in list order: a switch over
 * codes up to 104 made a 420 B jump table of pointers on the Cortex-M4
 * (every code fits a byte: a larger one would not compile, -Woverflow). */
#define BTI_STATUS_CODE(name, value, text) value,
#define BTI_STATUS_TEXT(name, value, text) text,
static const unsigned char codes[] = {BT_STATUS_LIST(BTI_STATUS_CODE)};
static const char *const texts[] = {BT_STATUS_LIST(BTI_STATUS_TEXT)};

const char *bt_strerror(int status) {
  unsigned k;
  for (k = 0; k < sizeof codes; k++)
    if (codes[k] == status) return texts[k];
  return "unknown boomtab status";
}
