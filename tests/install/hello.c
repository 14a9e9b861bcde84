/* Smallest user of an installed boomtab: built with nothing but
 * `cc hello.c $(pkg-config --cflags --libs boomtab)`.  Checks the header
 * and the library agree and the calls work; prints the version. */
#include <stdio.h>
#include <string.h>

#include <boomtab.h>

int main(void) {
  static const unsigned char not_a_table[32] = {'h', 'e', 'l', 'l', 'o'};
  bt_table t;
  uint32_t crc = bt_crc32(0, "123456789", 9);
  int rc = bt_table_load(&t, not_a_table, sizeof not_a_table);
  if (crc != 0xCBF43926u) {
    printf("hello: bt_crc32 gave 0x%08lx\n", (unsigned long)crc);
    return 1;
  }
  if (rc != BT_E_BAD_MAGIC || strlen(bt_strerror(rc)) == 0) {
    printf("hello: bt_table_load gave %d (%s)\n", rc, bt_strerror(rc));
    return 1;
  }
  printf("boomtab %s: crc 0x%08lx, load of a non-table: %s\n", BT_VERSION_STRING,
         (unsigned long)crc, bt_strerror(rc));
  return 0;
}
