// Tests of the plumbing library (common/): each piece once, with the forms its users rely on.
#include "common/angle.h"
#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/file_lock.h"
#include "common/format.h"
#include "common/input_file.h"
#include "common/process.h"
#include "common/registry.h"
#include "common/signals.h"
#include "common/staged_dir.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>

namespace l2d {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path p = fs::current_path() / ("tmp-common-" + name);
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// --- errors ---------------------------------------------------------------------------------

TEST(Errors, CarryTheirExitCodes) {
    EXPECT_EQ(InputError("x").exit_code(), 2);
    EXPECT_EQ(OutputError("x").exit_code(), 2);
    EXPECT_EQ(EngineError("x").exit_code(), 2);
    EXPECT_EQ(InternalError("x").exit_code(), 1);
    EXPECT_EQ(std::string(InputError::at("f.csv", 3, "bad").what()), "f.csv:3: bad");
    EXPECT_EQ(std::string(InputError::at("f.csv", 0, "bad").what()), "f.csv: bad");
    try {
        throw InputError("in");
    } catch (const Error& e) {  // one catch for every kind
        EXPECT_EQ(e.exit_code(), kExitBadInput);
    }
}

// --- atomic files ---------------------------------------------------------------------------

TEST(AtomicFile, CommitWritesAndLeavesNoTemporary) {
    const fs::path dir = fresh_dir("commit");
    {
        AtomicFile f(dir / "out.csv");
        f.stream() << "a,b\n1,2\n";
        EXPECT_FALSE(fs::exists(dir / "out.csv"));  // not before commit
        EXPECT_EQ(names_in(dir).size(), 1u);        // the temporary, beside the target
        EXPECT_EQ(names_in(dir)[0].rfind("out.csv.tmp.", 0), 0u) << names_in(dir)[0];
        f.commit();
    }
    EXPECT_EQ(slurp(dir / "out.csv"), "a,b\n1,2\n");
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, UncommittedFileLeavesTheOldContent) {
    const fs::path dir = fresh_dir("uncommitted");
    write_file_atomically(dir / "x.txt", "old");
    {
        AtomicFile f(dir / "x.txt");
        f.stream() << "new, half written";
    }
    EXPECT_EQ(slurp(dir / "x.txt"), "old");
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"x.txt"});
    write_file_atomically(dir / "x.txt", "new");
    EXPECT_EQ(read_whole_file(dir / "x.txt"), "new");
    EXPECT_EQ(try_read_whole_file(dir / "x.txt"), "new");
    EXPECT_EQ(try_read_whole_file(dir / "missing.txt"), std::nullopt);
}

TEST(AtomicFile, TemporaryNamesAreUnique) {
    const fs::path dir = fresh_dir("unique");
    AtomicFile a(dir / "same.txt"), b(dir / "same.txt");
    a.stream() << "a";
    b.stream() << "b";
    EXPECT_EQ(names_in(dir).size(), 2u);
    a.commit();
    b.commit();  // the last commit wins, neither writer saw the other's bytes
    EXPECT_EQ(slurp(dir / "same.txt"), "b");
}

TEST(AtomicFile, PermissionsFollowTheUmaskAsAPlainFileWould) {
    const fs::path dir = fresh_dir("mode");
    write_file_atomically(dir / "atomic.txt", "x");
    std::ofstream(dir / "plain.txt") << "x";
    struct stat a {}, p {};
    ASSERT_EQ(stat((dir / "atomic.txt").c_str(), &a), 0);
    ASSERT_EQ(stat((dir / "plain.txt").c_str(), &p), 0);
    EXPECT_EQ(a.st_mode & 0777, p.st_mode & 0777);
}

// A README review: a fresh `run --out DIR` was 0700 (mkdtemp's staging folder), a folder filled
// in place kept its 0755; now DIR gets what mkdir gives.
TEST(StagedDir, AFreshOutputFolderHasThePermissionsOfAPlainFolder) {
    const fs::path dir = fresh_dir("staged-mode");
    {
        StagedDir staged((dir / "out").string());
        std::ofstream(fs::path(staged.path()) / "a.txt") << "x";
        staged.commit();
    }
    fs::create_directory(dir / "plain");
    struct stat o {}, p {};
    ASSERT_EQ(stat((dir / "out").c_str(), &o), 0);
    ASSERT_EQ(stat((dir / "plain").c_str(), &p), 0);
    EXPECT_EQ(o.st_mode & 0777, p.st_mode & 0777);
    EXPECT_EQ(slurp(dir / "out" / "a.txt"), "x");
}

// A break-it review: `run --out np/a/b` that failed (a bad sumocfg) left the folders np/a it had
// created. They go with the staging folder now; a folder that was there stays, and so does a
// created one that holds something else by then.
TEST(StagedDir, AFailedRunLeavesNoFoldersItCreated) {
    const fs::path dir = fresh_dir("staged-parents");
    fs::create_directories(dir);
    { StagedDir staged((dir / "np" / "a" / "b").string()); }  // destroyed without commit
    EXPECT_FALSE(fs::exists(dir / "np"));
    EXPECT_TRUE(fs::exists(dir));
    {
        StagedDir staged((dir / "kept" / "b").string());
        std::ofstream(dir / "kept" / "other.txt") << "x";
    }
    EXPECT_TRUE(fs::exists(dir / "kept" / "other.txt"));
    {
        StagedDir staged((dir / "done" / "b").string());
        staged.commit();
    }
    EXPECT_TRUE(fs::is_directory(dir / "done" / "b"));
    // A name of 240 bytes is a legal folder name; the staging folder beside it must be one too.
    const std::string long_name(240, 'x');
    {
        StagedDir staged((dir / long_name).string());
        staged.commit();
    }
    EXPECT_TRUE(fs::is_directory(dir / long_name));
}

// A break-it review: a finished sweep left DIR/.sweep.lock behind. The holder removes the lock
// file; while it holds it, a second taker (another open file: flock conflicts even in one process)
// gets none, and a moved lock stays held.
TEST(FileLock, IsExclusiveAndLeavesNoFileBehind) {
    const fs::path dir = fresh_dir("file-lock");
    fs::create_directories(dir);
    const std::string path = (dir / ".x.lock").string();
    {
        std::optional<FileLock> first = FileLock::try_take(path);
        ASSERT_TRUE(first.has_value());
        EXPECT_TRUE(fs::exists(path));
        EXPECT_FALSE(FileLock::try_take(path).has_value());
        FileLock moved = std::move(*first);
        first.reset();  // the moved-from lock releases nothing
        EXPECT_TRUE(fs::exists(path));
        EXPECT_FALSE(FileLock::try_take(path).has_value());
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(FileLock::try_take(path).has_value());
    EXPECT_FALSE(fs::exists(path));
    try {
        (void)FileLock::try_take((dir / "no-such-dir" / ".x.lock").string());
        FAIL() << "no error";
    } catch (const OutputError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot lock " + (dir / "no-such-dir" / ".x.lock").string() + ": No such file"),
                  std::string::npos)
            << e.what();
    }
}

TEST(AtomicFile, ErrorsNameThePathAndTheReason) {
    try {
        write_file_atomically("/nonexistent-dir/out.csv", "x");
        FAIL() << "no error";
    } catch (const OutputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("/nonexistent-dir/out.csv"), std::string::npos) << what;
        EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
    }
    try {
        read_whole_file("/nonexistent-dir/in.csv");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/in.csv: cannot read"), std::string::npos) << e.what();
    }
}

// --- CSV ------------------------------------------------------------------------------------

TEST(Csv, SplitHandlesQuotesEmptyFieldsAndCarriageReturns) {
    using V = std::vector<std::string>;
    EXPECT_EQ(split_csv_line("a,b,c"), (V{"a", "b", "c"}));
    EXPECT_EQ(split_csv_line("a,,c,"), (V{"a", "", "c", ""}));
    EXPECT_EQ(split_csv_line(""), (V{""}));
    EXPECT_EQ(split_csv_line("1,2\r"), (V{"1", "2"}));
    EXPECT_EQ(split_csv_line("\"x, y\",\"say \"\"hi\"\"\",z"), (V{"x, y", "say \"hi\"", "z"}));
}

TEST(Csv, WriterQuotesOnlyWhatNeedsIt) {
    EXPECT_EQ(csv_field("plain"), "plain");
    EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
    EXPECT_EQ(csv_field("q\""), "\"q\"\"\"");
    const std::vector<std::string> fields{"x, y", "say \"hi\"", "", "3"};
    const std::string line = csv_line(fields);
    EXPECT_EQ(line, "\"x, y\",\"say \"\"hi\"\"\",,3\n");
    EXPECT_EQ(split_csv_line(line.substr(0, line.size() - 1)), fields);  // round trip
}

TEST(Csv, ReadCsvChecksRaggedRows) {
    const fs::path dir = fresh_dir("csv");
    write_file_atomically(dir / "ok.csv", "a,b\n1,2\n\n3,\"4,5\"\n");
    const CsvTable t = read_csv(dir / "ok.csv");
    EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b"}));
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(t.rows[1][1], "4,5");
    EXPECT_EQ(t.column("b"), 1);
    EXPECT_EQ(t.column("c"), -1);
    write_file_atomically(dir / "ragged.csv", "a,b\n1,2,3\n");
    try {
        read_csv(dir / "ragged.csv");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("ragged.csv:2: 3 fields, header has 2"), std::string::npos) << e.what();
    }
}

TEST(Csv, NumericReaderTrimsSkipsCommentsAndNamesFileAndLine) {
    const fs::path dir = fresh_dir("numeric");
    write_file_atomically(dir / "p.csv", "# a comment\n t_s , speed_mps\r\n0, 1.5\n+1,2\n");
    const NumericTable t = read_numeric_csv((dir / "p.csv").string(), {"t_s", "speed_mps"});
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(t.rows[0][1], 1.5);
    EXPECT_EQ(t.rows[1][0], 1.0);
    EXPECT_EQ(t.line_numbers, (std::vector<int>{3, 4}));
    write_file_atomically(dir / "bad.csv", "t_s,speed_mps\n0,x\n");
    try {
        read_numeric_csv((dir / "bad.csv").string(), {"t_s", "speed_mps"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.csv:2: column 'speed_mps' is not a number: 'x'"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(read_numeric_csv((dir / "p.csv").string(), {"t", "v"}), InputError);  // header
    EXPECT_THROW(read_text_csv((dir / "none.csv").string(), {"t"}), InputError);
    EXPECT_THROW(parse_number("inf", "", "c"), InputError);
}

TEST(Csv, ReaderStreamsRowsWithLineNumbers) {
    const fs::path dir = fresh_dir("reader");
    write_file_atomically(dir / "t.csv", "a,b\n1,2\n\r\n\n3,4\n5\n");
    CsvReader csv((dir / "t.csv").string());
    std::vector<std::string> header, row;
    ASSERT_TRUE(csv.next(header));
    EXPECT_EQ(csv.column(header, "b", "test header"), 1u);
    ASSERT_TRUE(csv.next_row(row, header.size()));
    EXPECT_EQ(row, (std::vector<std::string>{"1", "2"}));
    EXPECT_EQ(csv.line(), 2);
    ASSERT_TRUE(csv.next_row(row, header.size()));  // blank lines passed over
    EXPECT_EQ(csv.line(), 5);
    try {
        csv.next_row(row, header.size());
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("t.csv:6: expected 2 cells, got 1"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(csv.next(row));
    try {
        csv.column(header, "c", "test header");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("test header has no column 'c'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(CsvReader((dir / "none.csv").string()), InputError);
}

// --- number formatting ----------------------------------------------------------------------

TEST(Format, WholeTextParsers) {
    EXPECT_EQ(parse_integer("42"), 42);
    EXPECT_EQ(parse_integer("-7"), -7);
    EXPECT_EQ(parse_integer("4x"), std::nullopt);
    EXPECT_EQ(parse_integer(""), std::nullopt);
    EXPECT_EQ(parse_integer("99999999999999999999"), std::nullopt);
    EXPECT_EQ(parse_int("2147483648"), std::nullopt);
    EXPECT_EQ(parse_int("12"), 12);
    EXPECT_EQ(parse_finite("4.5"), 4.5);
    EXPECT_EQ(parse_finite("1e-3"), 1e-3);
    EXPECT_EQ(parse_finite("inf"), std::nullopt);
    EXPECT_EQ(parse_finite("nan"), std::nullopt);
    EXPECT_EQ(parse_finite("1.5 m"), std::nullopt);
    // Decimal only (a break-it review: --phi took the hexadecimal float 0x1p-1 as 0.5).
    EXPECT_EQ(parse_finite("0x1p-1"), std::nullopt);
    EXPECT_EQ(parse_finite("0X10"), std::nullopt);
    EXPECT_THROW(parse_angle("0x10"), InputError);
    EXPECT_EQ(format_cell(0.25), "0.25");
}

// Issue 13 F12: NaN and infinities were written as empty cells, indistinguishable from "no value".
// Now every formatter spells them nan / inf / -inf, and only an explicit nullopt is an empty cell.
TEST(Format, NonFiniteIsSpelledAndOnlyNoValueIsEmpty) {
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::pair<double, std::string> cases[] = {{nan, "nan"}, {-nan, "nan"}, {inf, "inf"}, {-inf, "-inf"}};
    for (const auto& [x, word] : cases) {
        EXPECT_EQ(format_number(x), word);
        EXPECT_EQ(format_number(x, NumberStyle::unsigned_zero), word);
        EXPECT_EQ(format_cell(x), word);
        EXPECT_EQ(format_fixed(x, 3), word);
        EXPECT_EQ(format_significant(x, 6), word);
        std::string micro;
        append_micro(micro, x);
        EXPECT_EQ(micro, word);
    }
    EXPECT_EQ(format_cell(std::nullopt), "");
    std::string micro = "a,";
    append_micro(micro, std::optional<double>());
    append_micro(micro, std::optional<double>(2.5));
    EXPECT_EQ(micro, "a,2.5");
}

// SUMO's errors span lines and end in a newline; the error line showed them as a literal \n.
TEST(ErrorMessage, ALibrarysMultiLineMessageBecomesOneLine) {
    EXPECT_EQ(joined_lines("Error: Vehicle 'a' has no valid route.\n  Quitting (on error).\n"),
              "Error: Vehicle 'a' has no valid route.; Quitting (on error).");
    EXPECT_EQ(joined_lines("one line"), "one line");
    EXPECT_EQ(joined_lines("\r\n \n"), "");
    EXPECT_EQ(printable_message(joined_lines("a\r\nb")), "a; b");
}

// Issue 13 point 8: messages echo the user's bytes escaped, once, in the error base.
TEST(ErrorMessage, NonPrintableBytesAreEscapedAndUtf8Kept) {
    EXPECT_EQ(printable_message("plain text, 1.5 m/s"), "plain text, 1.5 m/s");
    EXPECT_EQ(printable_message("a\x01" "b\x1b[31m\x7f\tc\nd\r"), "a\\x01b\\x1b[31m\\x7f\\tc\\nd\\r");
    EXPECT_EQ(printable_message(std::string("nul\0end", 7)), "nul\\x00end");
    EXPECT_EQ(printable_message("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x97"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x97");
    EXPECT_EQ(printable_message("\xff\xfe"), "\\xff\\xfe");                     // not UTF-8
    EXPECT_EQ(printable_message("\xc3"), "\\xc3");                               // truncated sequence
    EXPECT_EQ(printable_message("\xc0\xaf"), "\\xc0\\xaf");                     // overlong '/'
    EXPECT_EQ(printable_message("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // a surrogate
    EXPECT_EQ(printable_message("\xc2\x9b"), "\\xc2\\x9b");                     // C1 control (CSI)
    const std::string once = printable_message("\x01\xff");
    EXPECT_EQ(printable_message(once), once);
    // Every Error carries its message escaped; the exit code is kept.
    const InputError e(std::string("file\x1b]0;title\x07.csv: bad"));
    EXPECT_STREQ(e.what(), "file\\x1b]0;title\\x07.csv: bad");
    EXPECT_EQ(e.exit_code(), kExitBadInput);
}

TEST(Format, ShortestRoundTrip) {
    EXPECT_EQ(format_number(0.1), "0.1");
    EXPECT_EQ(format_number(30.0), "30");
    EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
    EXPECT_EQ(std::stod(format_number(1.0 / 3.0)), 1.0 / 3.0);
    EXPECT_EQ(format_number(-0.0), "-0");
    EXPECT_EQ(format_number(-0.0, NumberStyle::unsigned_zero), "0");
    EXPECT_EQ(format_number(-2.5, NumberStyle::unsigned_zero), "-2.5");
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(format_number(inf), "inf");
}

TEST(Format, FixedAndSignificant) {
    EXPECT_EQ(format_fixed(0.125, 2), "0.12");  // printf rounding of the binary value
    EXPECT_EQ(format_fixed(2.0, 4), "2.0000");
    EXPECT_EQ(format_fixed(-1e-9, 3), "-0.000");
    EXPECT_EQ(format_significant(130.0, 12), "130");
    EXPECT_EQ(format_significant(1.0 / 3.0, 4), "0.3333");
}

TEST(Format, MicroIsFixedSixDecimalsTrimmed) {
    std::string s;
    append_micro(s, 1.5);
    s += ',';
    append_micro(s, -0.0000004);
    s += ',';
    append_micro(s, std::nan(""));
    s += ',';
    append_micro(s, 12.3456789);
    s += ',';
    append_micro(s, -3.0);
    s += ',';
    append_micro(s, 1e13);
    EXPECT_EQ(s, "1.5,0,nan,12.345679,-3,1e+13");
}

// --- registry -------------------------------------------------------------------------------

TEST(Registry, CreatesByNameAndListsTheKnownOnes) {
    Registry<std::function<int(int)>> r("doubler", "--doubler: ");
    r.add("twice", "x 2", [](int x) { return 2 * x; });
    r.add("thrice", "x 3", [](int x) { return 3 * x; });
    EXPECT_EQ(r.create("twice", 4), 8);
    EXPECT_EQ(r.names(), (std::vector<std::string>{"thrice", "twice"}));
    EXPECT_EQ(r.summary("thrice"), "x 3");
    EXPECT_EQ(r.summary("nope"), "");
    EXPECT_TRUE(r.contains("twice"));
    try {
        r.create("nope", 1);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--doubler: unknown doubler 'nope' (known: thrice twice)");
    }
}

// A second entry under a taken name is refused and the first one kept (a consumer's plugin that
// registered "idm" used to replace the built-in controller without a word).
TEST(Registry, ANameRegisteredTwiceIsRefusedAndTheFirstKept) {
    Registry<std::function<int(int)>> r("doubler");
    r.add("twice", "x 2", [](int x) { return 2 * x; });
    try {
        r.add("twice", "impostor", [](int) { return 0; });
        FAIL() << "no error";
    } catch (const InternalError& e) {
        EXPECT_EQ(std::string(e.what()), "doubler 'twice' is registered twice (pick another name)");
    }
    EXPECT_EQ(r.create("twice", 4), 8);
    EXPECT_EQ(r.summary("twice"), "x 2");
}

// --- angles ---------------------------------------------------------------------------------

TEST(Angle, NumbersAndMultiplesOfPi) {
    EXPECT_DOUBLE_EQ(parse_angle("pi/4"), std::numbers::pi / 4);
    EXPECT_DOUBLE_EQ(parse_angle("pi / 2"), std::numbers::pi / 2);
    EXPECT_DOUBLE_EQ(parse_angle("3*pi/8"), 3 * std::numbers::pi / 8);
    EXPECT_DOUBLE_EQ(parse_angle("0.5*pi"), std::numbers::pi / 2);
    EXPECT_DOUBLE_EQ(parse_angle("pi"), std::numbers::pi);
    EXPECT_DOUBLE_EQ(parse_angle("-pi"), -std::numbers::pi);
    EXPECT_DOUBLE_EQ(parse_angle("0.25"), 0.25);
    EXPECT_DOUBLE_EQ(parse_angle("1.5708"), 1.5708);
    for (const char* bad : {"pi/0", "2pi", "half", "", "pi/", "inf", "1e999", "pi/2x"})
        EXPECT_THROW(parse_angle(bad), InputError) << bad;
}

// --- processes ------------------------------------------------------------------------------

TEST(Process, ExitCodesLogsAndMissingPrograms) {
    const fs::path dir = fresh_dir("process");
    const std::string log = (dir / "log").string();
    EXPECT_EQ(run_process({{"sh", "-c", "echo out; echo err >&2; exit 3"}, log}), 3);
    EXPECT_EQ(slurp(log), "out\nerr\n");
    EXPECT_EQ(run_process({{"sh", "-c", "echo again"}, log, /*append_log=*/true}), 0);
    EXPECT_EQ(slurp(log), "out\nerr\nagain\n");
    EXPECT_EQ(run_process({{"sh", "-c", "echo fresh"}, log}), 0);  // truncates by default
    EXPECT_EQ(slurp(log), "fresh\n");
    EXPECT_EQ(run_process({{"sh", "-c", "kill -TERM $$"}, log}), 128 + 15);
    EXPECT_EQ(run_process({{"/nonexistent/program"}, log}), 127);
    EXPECT_EQ(run_process({{"sh", "-c", "read x || exit 4"}, log}), 4);  // stdin is /dev/null
}

// start_function: a fork that runs a function with the parent's memory; its return value is the
// exit code, a throw is exit 2 with what() in the log; a multi-threaded parent is refused.
TEST(Process, StartFunctionRunsTheBodyInAForkWithTheParentsMemory) {
    const fs::path dir = fresh_dir("function");
    const std::string log = (dir / "log").string();
    const std::vector<int> loaded = {4, 5, 6};  // what the parent has in memory, e.g. training data
    EXPECT_EQ(wait_process(start_function([&] {
                  std::cout << "sum " << loaded[0] + loaded[1] + loaded[2] << "\n";
                  std::cerr << "to the same log\n";
                  return 7;
              }, log)).code(), 7);
    EXPECT_EQ(slurp(log), "sum 15\nto the same log\n");
    EXPECT_EQ(wait_process(start_function([]() -> int { throw std::runtime_error("bad seed"); }, log)).code(), 2);
    EXPECT_EQ(slurp(log), "bad seed\n");
    EXPECT_EQ(wait_process(start_function([] { return std::cin.get() == EOF ? 0 : 5; }, log)).code(), 0) << "stdin is /dev/null";
    std::atomic<bool> stop{false};
    std::thread other([&] {
        while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    EXPECT_THROW(start_function([] { return 0; }, log), InternalError);
    stop = true;
    other.join();
}

TEST(Process, CaptureOutputAndFirstErrorLine) {
    EXPECT_EQ(capture_output({"sh", "-c", "echo one; echo hidden >&2; echo two"}), "one\ntwo\n");
    EXPECT_EQ(capture_output({"/nonexistent/program"}), "");
    const fs::path dir = fresh_dir("errline");
    write_file_atomically(dir / "a.log", "starting\nError: no such edge\nmore\n");
    write_file_atomically(dir / "b.log", "first\nsecond\n");
    EXPECT_EQ(first_error_line((dir / "a.log").string()), "Error: no such edge");
    EXPECT_EQ(first_error_line((dir / "b.log").string()), "first");
    EXPECT_EQ(first_error_line((dir / "none.log").string()), "");
}

// --- checksum -------------------------------------------------------------------------------

TEST(Checksum, Fnv1a64ReferenceValues) {
    EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);  // the offset basis
    EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
    EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
    EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
    EXPECT_EQ(fnv1a64_hex("").size(), 16u);
}

TEST(Checksum, HashesInPiecesAndFilesLikeTheWhole) {
    const std::string a = "first part,", b = "second part\n";
    EXPECT_EQ(fnv1a64(b, fnv1a64(a)), fnv1a64(a + b));
    const fs::path dir = fresh_dir("checksum-file");
    std::string big(200000, 'x');  // more than one read buffer
    for (std::size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>('a' + i % 26);
    std::ofstream(dir / "f.bin", std::ios::binary) << big;
    std::uint64_t hash = 0, size = 0;
    ASSERT_TRUE(fnv1a64_file((dir / "f.bin").string(), hash, size));
    EXPECT_EQ(hash, fnv1a64(big));
    EXPECT_EQ(size, big.size());
    EXPECT_FALSE(fnv1a64_file((dir / "none").string(), hash, size));
}

// --- bounded input files (issue 13, F6) -------------------------------------------------------

std::string input_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(InputFile, ReadsRegularFilesAndRefusesEverythingElseAtOnce) {
    const fs::path dir = fresh_dir("input-file");
    std::ofstream(dir / "ok.txt") << "hello\n";
    EXPECT_EQ(read_regular_file((dir / "ok.txt").string(), 100, "test file"), "hello\n");
    EXPECT_EQ(check_regular_file((dir / "ok.txt").string(), 100, "test file"), 6u);
    // A spreadsheet's UTF-8 byte order mark is dropped (it made "t_s" read as "\xEF\xBB\xBFt_s").
    std::ofstream(dir / "bom.csv") << "\xEF\xBB\xBFt_s,speed_mps\n";
    EXPECT_EQ(read_regular_file((dir / "bom.csv").string(), 100, "test file"), "t_s,speed_mps\n");
    std::ofstream(dir / "inner.txt") << "a\xEF\xBB\xBF\n";
    EXPECT_EQ(read_regular_file((dir / "inner.txt").string(), 100, "test file"), "a\xEF\xBB\xBF\n") << "only a leading one";
    // UTF-16 text is said as such (a break-it review's grid: "'\xff\xfee\x00n...' is not an option name").
    std::ofstream(dir / "utf16.txt", std::ios::binary) << std::string("\xFF\xFEp\0h\0i\0", 8);
    EXPECT_EQ(input_error([&] { read_regular_file((dir / "utf16.txt").string(), 100, "grid file"); }),
              (dir / "utf16.txt").string() + ": grid file is UTF-16 text (its first bytes are a UTF-16 byte order mark): save it as UTF-8");
    // A FIFO without a writer: opening it the usual way blocks forever.
    const std::string fifo = (dir / "in.fifo").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    EXPECT_EQ(input_error([&] { read_regular_file(fifo, 100, "test file"); }), fifo + ": is a FIFO, not a regular file (test file)");
    EXPECT_EQ(input_error([&] { read_regular_file("/dev/zero", 100, "model file"); }),
              "/dev/zero: is a character device, not a regular file (model file)");
    EXPECT_EQ(input_error([&] { read_regular_file(dir.string(), 100, "grid file"); }),
              dir.string() + ": is a directory, not a regular file (grid file)");
    EXPECT_EQ(input_error([&] { read_regular_file((dir / "none").string(), 100, "grid file"); }),
              (dir / "none").string() + ": cannot open grid file: No such file or directory");
    // Size cap: 6 bytes against a limit of 5.
    EXPECT_EQ(input_error([&] { read_regular_file((dir / "ok.txt").string(), 5, "lead profile"); }),
              (dir / "ok.txt").string() + ": lead profile is 6 bytes, above the limit of 5 bytes");
    // Symbolic links to regular files are fine (the shipped data may be linked).
    fs::create_symlink(dir / "ok.txt", dir / "link.txt");
    EXPECT_EQ(read_regular_file((dir / "link.txt").string(), 100, "test file"), "hello\n");
}

TEST(InputFile, CsvReadersUseTheBoundedOpen) {
    const fs::path dir = fresh_dir("input-csv");
    const std::string fifo = (dir / "t.fifo").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    EXPECT_NE(input_error([&] { read_numeric_csv(fifo, {"t_s", "speed_mps"}, "lead profile"); })
                  .find("is a FIFO, not a regular file (lead profile)"),
              std::string::npos);
    EXPECT_NE(input_error([&] { CsvReader r(fifo); }).find("is a FIFO"), std::string::npos);
    EXPECT_NE(input_error([&] { read_csv("/dev/zero"); }).find("is a character device"), std::string::npos);
    EXPECT_NE(input_error([&] { CsvReader r("/dev/zero"); }).find("is a character device"), std::string::npos);
}

// --- clean interrupts (issue 13, point 4) ------------------------------------------------------

TEST(Signals, InterruptScopeTurnsSignalsIntoAFlagAndAnExitCode) {
    // Each TEST runs in its own process under ctest, so the pending flag stays in this one.
    EXPECT_EQ(interrupt_signal(), 0);
    EXPECT_NO_THROW(throw_if_interrupted());
    const fs::path dir = fresh_dir("signals");
    {
        const InterruptScope outer;
        {
            const InterruptScope inner;  // nested: the outer keeps the handlers installed
        }
        TempPath tmp(dir / "work");
        fs::create_directories(tmp.path() / "sub");
        ASSERT_EQ(::raise(SIGHUP), 0);  // without the handler this would end the test process
        EXPECT_EQ(interrupt_signal(), SIGHUP);
        ASSERT_EQ(::raise(SIGTERM), 0);
        EXPECT_EQ(interrupt_signal(), SIGHUP) << "the first signal is kept";
        try {
            throw_if_interrupted();
            FAIL() << "no Interrupted";
        } catch (const Interrupted& e) {
            EXPECT_EQ(e.exit_code(), 128 + SIGHUP);
            EXPECT_EQ(e.signal(), SIGHUP);
            EXPECT_EQ(std::string(e.what()), "interrupted by SIGHUP");
        }
    }
    EXPECT_FALSE(fs::exists(dir / "work")) << "TempPath removes its folder when the scope unwinds";
    // The previous disposition (default) is back: SIGINT is restored, checked without dying by
    // asking for the current action.
    struct sigaction now {};
    sigaction(SIGINT, nullptr, &now);
    EXPECT_EQ(now.sa_handler, SIG_DFL);
    TempPath kept(dir / "kept");
    fs::create_directories(kept.path());
    kept.release();
    EXPECT_EQ(signal_name(SIGINT), "SIGINT");
    EXPECT_EQ(signal_name(SIGTERM), "SIGTERM");
    // The outermost scope's end cleared the flag (a review of building on the library: after one
    // interrupted l2d::run(), every later run in the process threw Interrupted at once).
    EXPECT_EQ(interrupt_signal(), 0);
    const InterruptScope again;
    EXPECT_NO_THROW(throw_if_interrupted());
}

TEST(Signals, MakeTempDirCreatesUniqueFolders) {
    const fs::path dir = fresh_dir("tempdir");
    const fs::path a = make_temp_dir(dir, "x-"), b = make_temp_dir(dir, "x-");
    EXPECT_NE(a, b);
    EXPECT_TRUE(fs::is_directory(a));
    EXPECT_EQ(a.filename().string().rfind("x-", 0), 0u);
    EXPECT_THROW(make_temp_dir(dir / "none", "x-"), OutputError);
}

}  // namespace
}  // namespace l2d
