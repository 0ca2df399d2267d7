// Where the shipped data (data/ of the source tree: lead_profiles/, idm_params/, models/, ...) and
// the plotting scripts (tools/plot/) are found at run time. No path is compiled in: the binaries
// and libraries find them relative to their own location, so a build tree, an installed prefix
// (`cmake --install build --prefix P`) and a copy of that prefix elsewhere all work.
//
// data_dir() is, the first that applies:
//   1. $L2D_DATA_DIR when set and non-empty (taken as given; a wrong one fails when a file is opened);
//   2. for D = the directory of the library or executable holding this code (dladdr), then the
//      directory of the running executable (/proc/self/exe), and for each of D, D/.., D/../..,
//      D/../../.. (in that order, first D, then its parents):
//        <dir>/share/learn2drive       if it is a directory: an installed prefix (bin/, lib/ and
//                                      lib/python3.X/site-packages/ are at most three levels below);
//        the line in <dir>/learn2drive-data-dir   if that file exists: a build tree (the build writes
//                                      this one-line file holding the source tree's data/ folder).
// Scripts: plot_script_path(name) is <prefix>/share/learn2drive/plot/<name> for an installed prefix
// and <source>/tools/plot/<name> in a build tree (the data folder's sibling tools/plot/).
#pragma once

#include <optional>
#include <string>

namespace l2d {

/// The shipped-data directory by the rule above, or nullopt when none applies.
std::optional<std::string> find_data_dir();

/// data_dir/<relative>, e.g. data_path("models/lstm_svo.l2dm"). Never throws (it also builds option
/// defaults at start-up): when no data directory is found the result is
/// "<learn2drive data not found: set L2D_DATA_DIR>/<relative>", so opening it fails with a message
/// that names the remedy.
std::string data_path(const std::string& relative);

/// The plotting script `name` (e.g. "l2d_plot.py"), by the rule above; never throws (like data_path):
/// when no data directory is found, "<learn2drive data not found: set L2D_DATA_DIR>/plot/<name>".
std::string plot_script_path(const std::string& name);

}  // namespace l2d
