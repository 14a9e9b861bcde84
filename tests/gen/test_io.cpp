// gen/io: bounded reads (regular files only, size limit checked first),
// atomic writes (old or new content, never a mix; no temporary left), and
// gnuplot started without a shell: a script in a directory whose name holds
// quotes, $(), backticks, spaces and a newline runs, writes its PNG where
// asked, and nothing in the name is executed.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "io/files.hpp"
#include "io/gnuplot.hpp"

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

// `f` throws io::FileError whose message contains `part`.
template <class F>
static void expect_file_error(F f, const std::string& part) {
  try {
    f();
  } catch (const io::FileError& e) {
    if (std::string(e.what()).find(part) == std::string::npos) {
      print_error("message \"%s\" lacks \"%s\"\n", e.what(), part.c_str());
      fail();
    }
    return;
  }
  print_error("no FileError (expected one naming \"%s\")\n", part.c_str());
  fail();
}

static void test_bounded_reads(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  assert_false(d.empty());
  expect_file_error([&] { io::read_file(d, 1000, "table"); },
                    d + ": not a regular file (a directory)");
  expect_file_error([&] { io::read_file("/dev/zero", 1000, "table"); },
                    "/dev/zero: not a regular file");
  expect_file_error([&] { io::read_file(d + "/missing", 1000, "table"); }, "cannot open the table");
  io::write_file_atomic(d + "/f", std::string(100, 'x'));
  expect_file_error([&] { io::read_file(d + "/f", 99, "table"); },
                    "larger than the limit of 99 bytes");
  assert_int_equal(io::read_file(d + "/f", 100, "table").size(), 100);
  assert_int_equal(io::read_file_bytes(d + "/f", 100, "table").size(), 100);
  std::remove((d + "/f").c_str());
  rmdir(d.c_str());
}

static void test_atomic_write(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  const std::string f = d + "/out.txt";
  io::write_file_atomic(f, std::string("old"));
  io::write_file_atomic(f, std::string("new content"));
  assert_true(io::read_file(f, 100, "file") == "new content");
  struct stat st {};
  assert_int_equal(stat(f.c_str(), &st), 0);
  assert_int_equal(st.st_mode & 0777, 0644);
  // No temporary file is left behind, and a missing directory names the file.
  assert_int_equal(std::system(("test $(ls -A '" + d + "' | wc -l) -eq 1").c_str()), 0);
  expect_file_error([&] { io::write_file_atomic(d + "/no/such/dir/x", std::string("x")); },
                    d + "/no/such/dir/x: cannot create a temporary file");
  std::remove(f.c_str());
  rmdir(d.c_str());
}

static void test_gnuplot_hostile_path(void** state) {
  (void)state;
  const std::string d = make_temp_dir();
  // An executed name would create EXECUTED in the working directory.
  const std::string sub = d + "/p';touch EXECUTED;' q$(touch EXECUTED)`touch EXECUTED`\nz";
  assert_int_equal(mkdir(sub.c_str(), 0755), 0);
  const std::string png = sub + "/plot.png", gp = sub + "/plot.gp";
  {
    std::ofstream g(gp);
    g << "set terminal pngcairo size 200,100\nset output '"
      << "plot.png"
      << "'\nplot x\n";
  }
  // gnuplot resolves the output name against its working directory, so the
  // script names it relative and runs from the plot directory.
  const std::string cwd = getcwd(nullptr, 0) ? std::string(getcwd(nullptr, 0)) : std::string(".");
  assert_int_equal(chdir(sub.c_str()), 0);
  io::run_gnuplot("test", gp);
  assert_int_equal(chdir(cwd.c_str()), 0);
  assert_true(exists(png));
  assert_false(exists(sub + "/EXECUTED"));
  assert_false(exists(d + "/EXECUTED"));
  assert_false(exists("EXECUTED"));
  // A script that fails is an error naming the script.
  {
    std::ofstream g(sub + "/bad.gp");
    g << "this is not gnuplot\n";
  }
  bool threw = false;
  try {
    io::run_gnuplot("test", sub + "/bad.gp");
  } catch (const std::runtime_error& e) {
    threw = std::string(e.what()).find("test: gnuplot failed on " + sub + "/bad.gp") == 0;
  }
  assert_true(threw);
  assert_int_equal(std::system(("rm -rf -- '" + d + "'").c_str()), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bounded_reads),
      cmocka_unit_test(test_atomic_write),
      cmocka_unit_test(test_gnuplot_hostile_path),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
