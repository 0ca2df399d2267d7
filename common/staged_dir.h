// An output folder whose files appear together or not at all (`learn2drive run --out DIR`).
//
// StagedDir(DIR) takes an exclusive lock on DIR (a FileLock on "<parent>/.<name>.lock", an empty
// file removed again at the end; a second run on the same DIR gets InputError "busy"), then creates a private
// staging folder "<parent>/.<name>.staging-XXXXXX" (mkdtemp: unique, same filesystem as DIR; its
// mode then set to what mkdir would give, 0777 less the umask).
// Every output is written into path(). commit() fsyncs the staging folder and makes it DIR in one
// step: rename() when DIR does not exist, renameat2(RENAME_EXCHANGE) when it is empty or holds an
// earlier run and nothing else (a manifest.json, and every entry a namesake of a new output: the
// earlier complete set is swapped out whole, then removed). A folder with any other file of the
// user's (a sweep point's point.cfg and log, the scenario files of `--out .` in a scenario folder,
// an earlier run's fcd.xml that this run does not write) is never replaced: an earlier
// manifest.json is removed, the outputs are moved in one by one and the new manifest.json last, so
// a reader that checks for manifest.json sees all outputs or none of them, and the user's files stay.
// Destroyed without commit() (an error, an interrupt unwinding), the staging folder is removed:
// nothing new is visible and an earlier set in DIR is left whole, and the folders above DIR that
// the constructor created are removed again when empty. Errors carry errno's text.
#pragma once

#include "file_lock.h"

#include <optional>
#include <string>
#include <vector>

namespace l2d {

class StagedDir {
public:
    /// `option` names the user's option in messages ("--out"). Throws InputError / OutputError.
    StagedDir(std::string dir, std::string option = "--out");
    ~StagedDir();
    StagedDir(const StagedDir&) = delete;
    StagedDir& operator=(const StagedDir&) = delete;

    /// The staging folder to write into (absolute).
    const std::string& path() const { return staging_; }
    /// The final folder as given.
    const std::string& dir() const { return dir_; }
    /// Makes the staged files DIR; throws OutputError (then nothing changed in DIR).
    void commit();

private:
    std::string dir_, option_, staging_;
    std::optional<FileLock> lock_;
    bool committed_ = false;
    bool merge_ = false;  // DIR holds files of the user's: move the outputs in, manifest.json last
    std::vector<std::string> created_parents_;  // folders above DIR it created, deepest first
};

// Stale staging folders of runs killed with SIGKILL are removed by the next StagedDir on the same
// DIR, once it holds the lock (no other run can be writing them then).

}  // namespace l2d
