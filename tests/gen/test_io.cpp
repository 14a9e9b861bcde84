// gen/io and the table-file reader on hostile input:
//  - bounded reads: regular files only (a directory, /dev/zero, a FIFO are
//    refused at once, naming the file), the size checked before reading;
//  - atomic writes: a set of files lands whole or not at all; a failed
//    write (a file-size limit standing in for a full disk), a target that is
//    a directory, or SIGTERM before the commit leave no temporary file and
//    no target changed; a replaced file keeps its mode;
//  - directory locks: a second holder waits until the first lets go;
//  - strict text conversions (numbers, lists, UTF-8) shared by every reader;
//  - table files: oversized, control characters or bad UTF-8 in the name;
//  - gnuplot without a shell: a script in a directory whose name holds
//    quotes, $(), backticks, spaces and a newline runs, writes its PNG where
//    asked (atomically: no .part left), and nothing in the name is executed.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <string>
#include <vector>

#include "io/files.hpp"
#include "io/gnuplot.hpp"
#include "io/text.hpp"
#include "tables/table_file.hpp"

#include "bt_test.h"

using namespace boomtab;

static std::string make_temp_dir() {
  char t[] = "/tmp/boomtab-test-io.XXXXXX";
  if (!mkdtemp(t)) return "";
  return t;
}

static bool exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0;
}

// The names in directory `d` (without . and ..), sorted.
static std::vector<std::string> listing(const std::string& d) {
  std::vector<std::string> v;
  DIR* dir = opendir(d.c_str());
  if (!dir) return v;
  while (const dirent* e = readdir(dir))
    if (std::strcmp(e->d_name, ".") && std::strcmp(e->d_name, "..")) v.push_back(e->d_name);
  closedir(dir);
  std::sort(v.begin(), v.end());
  return v;
}

static void remove_tree(const std::string& d) {
  assert_int_equal(std::system(("rm -rf -- '" + d + "'").c_str()), 0);
}

// `f` throws an exception of type E whose message contains `part`.
template <class E = io::FileError, class F>
static void expect_error(F f, const std::string& part) {
  try {
    f();
  } catch (const E& e) {
    if (std::string(e.what()).find(part) == std::string::npos) {
      print_error("message \"%s\" lacks \"%s\"\n", e.what(), part.c_str());
      fail();
    }
    return;
  }
  print_error("no error (expected one naming \"%s\")\n", part.c_str());
  fail();
}

static void test_bounded_reads(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  assert_false(d.empty());
  expect_error([&] { io::read_file(d, 1000, "table"); }, d + ": not a regular file (a directory)");
  expect_error([&] { io::read_file("/dev/zero", 1000, "table"); }, "/dev/zero: not a regular file");
  expect_error([&] { io::read_file(d + "/missing", 1000, "table"); }, "cannot open the table");
  // A FIFO without a writer is refused at once instead of waiting.
  const std::string fifo = d + "/fifo";
  assert_int_equal(mkfifo(fifo.c_str(), 0600), 0);
  expect_error([&] { io::read_file(fifo, 1000, "table"); }, fifo + ": not a regular file");
  io::write_file_atomic(d + "/f", std::string(100, 'x'));
  expect_error([&] { io::read_file(d + "/f", 99, "table"); }, "larger than the limit of 99 bytes");
  assert_int_equal(io::read_file(d + "/f", 100, "table").size(), 100);
  assert_int_equal(io::read_file_bytes(d + "/f", 100, "table").size(), 100);
  remove_tree(d);
}

static void test_atomic_write(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  const std::string f = d + "/out.txt";
  io::write_file_atomic(f, std::string("old"));
  chmod(f.c_str(), 0600);
  io::write_file_atomic(f, std::string("new content"));
  assert_true(io::read_file(f, 100, "file") == "new content");
  struct stat st {};
  assert_int_equal(stat(f.c_str(), &st), 0);
  assert_int_equal(st.st_mode & 0777, 0600);  // a replaced file keeps its mode
  io::write_file_atomic(d + "/fresh", std::string("x"));
  assert_int_equal(stat((d + "/fresh").c_str(), &st), 0);
  assert_int_equal(st.st_mode & 0777, 0644);
  // No temporary file is left behind, and a missing directory names the file.
  assert_int_equal(listing(d).size(), 2);
  expect_error([&] { io::write_file_atomic(d + "/no/such/dir/x", std::string("x")); },
               d + "/no/such/dir/x: cannot create a temporary file");
  expect_error([&] { io::write_file_atomic(d + "/", std::string("x")); }, "not a file name");
  remove_tree(d);
}

static void test_atomic_set(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  io::write_file_atomic(d + "/a", std::string("old a"));
  {  // committed: all of them
    io::AtomicFiles s;
    s.add(d + "/a", std::string("new a"));
    s.add(d + "/b", std::string("new b"));
    s.commit();
  }
  assert_true(io::read_file(d + "/a", 100, "f") == "new a");
  assert_true(io::read_file(d + "/b", 100, "f") == "new b");
  {  // destroyed before the commit: none of them, no temporary
    io::AtomicFiles s;
    s.add(d + "/a", std::string("newer a"));
    s.add(d + "/c", std::string("c"));
  }
  assert_true(io::read_file(d + "/a", 100, "f") == "new a");
  assert_true((listing(d) == std::vector<std::string>{"a", "b"}));
  // A target that is a directory, or a name given twice, fails the whole set.
  assert_int_equal(mkdir((d + "/sub").c_str(), 0755), 0);
  {
    io::AtomicFiles s;
    s.add(d + "/a", std::string("x"));
    expect_error([&] { s.add(d + "/sub", std::string("y")); },
                 d + "/sub: cannot write: it is a directory");
    expect_error([&] { s.add(d + "/b", std::string("1")), s.add(d + "/b", std::string("2")); },
                 "written twice");
  }
  assert_true(io::read_file(d + "/a", 100, "f") == "new a");
  assert_true((listing(d) == std::vector<std::string>{"a", "b", "sub"}));
  remove_tree(d);
}

// Runs `body` in a child process; returns its wait status.
template <class F>
static int in_child(F body) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

static void test_write_failure_and_signal(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  io::write_file_atomic(d + "/t", std::string("old"));
  // A disk that fills up: a file-size limit makes write() fail (EFBIG) the
  // way ENOSPC does; the error names the target, the old file stays.
  const int st1 = in_child([&] {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &lim);
    try {
      io::AtomicFiles s;
      s.add(d + "/u", std::string(100, 'u'));
      s.add(d + "/t", std::string(10000, 'n'));
      s.commit();
    } catch (const io::FileError& e) {
      _exit(std::string(e.what()).find(d + "/t: cannot write: File too large") == 0 ? 3 : 4);
    }
    _exit(5);
  });
  assert_true(WIFEXITED(st1));
  assert_int_equal(WEXITSTATUS(st1), 3);
  assert_true(io::read_file(d + "/t", 100, "f") == "old");
  assert_true((listing(d) == std::vector<std::string>{"t"}));
  // SIGTERM before the commit: the process dies of it, its temporary files go.
  const int st2 = in_child([&] {
    io::AtomicFiles s;
    s.add(d + "/t", std::string("new"));
    s.add(d + "/v", std::string("v"));
    raise(SIGTERM);
    _exit(6);
  });
  assert_true(WIFSIGNALED(st2));
  assert_int_equal(WTERMSIG(st2), SIGTERM);
  assert_true(io::read_file(d + "/t", 100, "f") == "old");
  assert_true((listing(d) == std::vector<std::string>{"t"}));
  remove_tree(d);
}

static void test_directories_and_lock(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  assert_true(io::make_directories(d + "/x/y/z"));
  assert_false(io::make_directories(d + "/x/y/z/"));
  io::write_file_atomic(d + "/file", std::string("x"));
  expect_error([&] { io::make_directories(d + "/file/sub"); },
               d + "/file: exists and is not a directory");
  assert_true(io::dir_name("a/b/") == "a" && io::dir_name("b") == "." && io::dir_name("/b") == "/");
  assert_true(io::base_name("a/b") == "b" && io::base_name("a/") == "");
  // A child holds the lock for 0.6 s; the parent's lock waits for it.
  int go[2];
  assert_int_equal(pipe(go), 0);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    io::DirLock lock(d, "child");
    char c = 1;
    if (write(go[1], &c, 1) != 1) _exit(1);
    usleep(600000);
    _exit(0);
  }
  char c;
  assert_int_equal(read(go[0], &c, 1), 1);
  const auto t0 = std::chrono::steady_clock::now();
  { io::DirLock lock(d, "parent"); }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int status = 0;
  waitpid(pid, &status, 0);
  assert_true(waited > 0.4);
  close(go[0]);
  close(go[1]);
  remove_tree(d);
}

static void test_text(void** state) {
  (void)state;
  double v = -1;
  assert_true(io::parse_double("1e-310", v).empty());  // a subnormal is a number
  assert_true(v > 0 && v < 1e-300);
  for (const char* s : {"-0.5", ".5", "5.", "+1", "1E3", "0"})
    assert_true(io::parse_double(s, v).empty());
  for (const char* s :
       {"", "nan", "NaN", "inf", "-inf", "0x10", " 1", "1 ", "1e", "1,5", "--1", "."})
    assert_false(io::parse_double(s, v).empty());
  assert_true(io::parse_double("1e400", v).find("out of range") != std::string::npos);
  assert_true(io::parse_double("", v).find("empty") != std::string::npos);
  long long k = 0;
  assert_true(io::parse_integer("12", 1, 20, k).empty() && k == 12);
  assert_false(io::parse_integer("21", 1, 20, k).empty());
  assert_false(io::parse_integer("1.0", 1, 20, k).empty());
  assert_false(io::parse_integer("99999999999999999999", 1, 20, k).empty());
  assert_false(io::parse_integer("", 1, 20, k).empty());
  using V = std::vector<std::string>;
  assert_true((io::split_list("a,b") == V{"a", "b"}));
  assert_true((io::split_list("a b") == V{"a", "b"}));
  assert_true((io::split_list(" a , b ") == V{"a", "b"}));
  assert_true((io::split_list("a,") == V{"a", ""}));
  assert_true((io::split_list(",a") == V{"", "a"}));
  assert_true((io::split_list("a,,b") == V{"a", "", "b"}));
  assert_true((io::split_list("") == V{""}));
  assert_true((io::split_list("  ") == V{""}));
  size_t at = 99;
  assert_true(io::valid_utf8("na\xc3\xafve \xe2\x82\xac \xf0\x9f\x9a\x80"));
  assert_false(io::valid_utf8("ab\xff", &at));
  assert_int_equal(at, 2);
  for (const char* bad : {"\xc0\x80", "\xed\xa0\x80", "\xe2\x82", "\xf4\x90\x80\x80", "\x80"})
    assert_false(io::valid_utf8(bad));
  assert_true(io::has_control_char("a\x1b", &at) && at == 1);
  assert_false(io::has_control_char("plain-name_1.0"));
  assert_true(io::quoted("a\"b\n\x1b\xff") == "\"a\\\"b\\n\\x1b\\xff\"");
}

// A copy of a shipped table with its name field replaced and the CRC redone.
static std::vector<unsigned char> table_named(const std::string& name) {
  std::vector<unsigned char> b = io::read_file_bytes("tables/mms-like-f0.30.btab", 1 << 20, "t");
  std::memset(&b[192], 0, BT_NAME_BYTES);
  std::memcpy(&b[192], name.data(), name.size());
  const uint32_t crc = bt_crc32(0, b.data(), b.size() - 4);
  for (int i = 0; i < 4; i++) b[b.size() - 4 + i] = static_cast<unsigned char>(crc >> (8 * i));
  return b;
}

static void test_table_files(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  std::vector<unsigned char> bytes;
  bt_table t;
  io::write_file_atomic(d + "/ok.btab", table_named("renamed-ok"));
  load_table_file("test", d + "/ok.btab", bytes, &t);
  assert_string_equal(t.spacecraft_name, "renamed-ok");
  io::write_file_atomic(d + "/esc.btab", table_named("evil\x1b[2J"));
  expect_error<std::runtime_error>(
      [&] { load_table_file("test", d + "/esc.btab", bytes, &t); },
      "test: " + d + "/esc.btab: spacecraft_name holds a control character (at byte 196)");
  io::write_file_atomic(d + "/utf.btab", table_named("caf\xe9"));
  expect_error<std::runtime_error>([&] { load_table_file("test", d + "/utf.btab", bytes, &t); },
                                   "spacecraft_name is not valid UTF-8 (at byte 195)");
  // Larger than any table the format allows: refused before a byte is read
  // (a sparse file, so the test costs no disk).
  const std::string big = d + "/big.btab";
  const int fd = open(big.c_str(), O_WRONLY | O_CREAT, 0644);
  assert_true(fd >= 0);
  assert_int_equal(ftruncate(fd, static_cast<off_t>(kMaxTableBytes + 1)), 0);
  close(fd);
  expect_error<std::runtime_error>([&] { load_table_file("test", big, bytes, &t); },
                                   "larger than the limit of " + std::to_string(kMaxTableBytes));
  expect_error<std::runtime_error>([&] { load_table_file("test", d, bytes, &t); },
                                   "test: " + d + ": not a regular file (a directory)");
  io::write_file_atomic(d + "/empty.btab", std::string());
  expect_error<std::runtime_error>([&] { load_table_file("test", d + "/empty.btab", bytes, &t); },
                                   "empty file");
  // The bound is the format's: a full table of 8 booms x 1024 knots x 64
  // parts and 32 pair grids of 256 x 256 nodes.
  assert_int_equal(kMaxTableBytes,
                   4096 + 8 * 40 + 8 * (72 + 512 + 204800) + 32 * (24 + 4096 + 176 * 65536) + 4);
  remove_tree(d);
}

static void test_gnuplot_hostile_path(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  // An executed name would create EXECUTED in the working directory.
  const std::string sub = d + "/p';touch EXECUTED;' q$(touch EXECUTED)`touch EXECUTED`\n\"z";
  assert_int_equal(mkdir(sub.c_str(), 0755), 0);
  io::write_file_atomic(sub + "/plot.gp", std::string(io::kGnuplotPrologue) +
                                              "set terminal pngcairo size 200,100\n" +
                                              io::gnuplot_set_output("plot.png") + "set title " +
                                              io::gnuplot_quote("it's\nfine") + "\nplot x\n");
  io::run_gnuplot("test", sub, "plot.gp", {"plot.png"});
  assert_true(exists(sub + "/plot.png"));
  assert_true((listing(sub) == std::vector<std::string>{"plot.gp", "plot.png"}));
  assert_false(exists(sub + "/EXECUTED"));
  assert_false(exists(d + "/EXECUTED"));
  assert_false(exists("EXECUTED"));
  assert_true(io::gnuplot_quote("it's\nfine") == "'it''s fine'");
  // A script that fails is an error naming the script, and leaves no part.
  io::write_file_atomic(sub + "/bad.gp",
                        std::string(io::kGnuplotPrologue) + "set terminal pngcairo\n" +
                            io::gnuplot_set_output("bad.png") + "this is not gnuplot\n");
  expect_error<std::runtime_error>([&] { io::run_gnuplot("test", sub, "bad.gp", {"bad.png"}); },
                                   "test: gnuplot failed on " + sub + "/bad.gp");
  assert_true((listing(sub) == std::vector<std::string>{"bad.gp", "plot.gp", "plot.png"}));
  // A script that does not write an output it should have.
  expect_error<std::runtime_error>(
      [&] {
        io::run_gnuplot("test", sub, "plot.gp", {"plot.png", "other.png"});
      },
      "it did not write other.png");
  remove_tree(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bounded_reads),        cmocka_unit_test(test_atomic_write),
      cmocka_unit_test(test_atomic_set),           cmocka_unit_test(test_write_failure_and_signal),
      cmocka_unit_test(test_directories_and_lock), cmocka_unit_test(test_text),
      cmocka_unit_test(test_table_files),          cmocka_unit_test(test_gnuplot_hostile_path),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
