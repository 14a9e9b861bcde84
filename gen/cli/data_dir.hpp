// Where the tool finds its data: the default tables (and a copy of the
// default spacecraft) that `make tables` writes to tables/ and `make
// install` puts in PREFIX/share/boomtab.  A table or spacecraft given by
// path on the command line never comes through here: it always wins.
#pragma once
#include <string>
#include <vector>

namespace boomtab::cli {

// The data directory, the first of
//   1. $BOOMTAB_DATA, when set and not empty (it must be a directory: a
//      wrong value is an error, never skipped);
//   2. <directory of the running executable>/../share/boomtab, the data of
//      an installed tool (PREFIX/bin/boomtab -> PREFIX/share/boomtab, for
//      any PREFIX, DESTDIR staging and the .deb alike);
//   3. <directory of the running executable>/../tables, the source tree's
//      tables/ for the tool built in build/.
// Throws std::runtime_error "<cmd>: ..." naming every place looked at when
// none is a directory.
std::string data_dir(const std::string& cmd);

// The default tables of the default spacecraft in data_dir(), one per fuel
// fill fraction 0.1 ... 1.0, ascending (the files need not exist).
std::vector<std::string> default_table_paths(const std::string& cmd);

// The default table at one of those fuel fractions.
std::string default_table_path(const std::string& cmd, double fuel);

}  // namespace boomtab::cli
