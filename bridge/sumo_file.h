// SUMO's XML input files as SUMO reads them: plain text or gzip-compressed (a network
// `city.net.xml.gz`, an additional file `detectors.add.xml.gz`). SUMO tells the two apart by the
// file's first bytes, not by its name, and so do these: a file that starts with gzip's magic bytes
// (0x1f 0x8b) is inflated, any other is read as it is. A break-it review's gzipped network was
// read as plain text, so the junction rules (sumo_network.h, JunctionLinks) found no yield link
// and AVs drove through yield lines into the traffic they had to let pass (2 collisions on a
// roundabout, none with the same network uncompressed); a gzipped additional file was refused as
// "not well-formed XML", though SUMO loads it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace l2d {

/// True when `path` starts with gzip's magic bytes (false for a shorter or unreadable file).
bool is_gzip_file(const std::string& path);

/// The text of `path`, inflated when it is gzip-compressed (concatenated members as one text, as
/// zlib and SUMO read them), with read_regular_file's checks (common/input_file.h: a regular file,
/// at most max_bytes on disk, a leading UTF-8 byte order mark dropped); the inflated text is capped
/// at max_bytes too. Throws InputError naming the file and `what` (a corrupt or truncated gzip stream
/// as well).
std::string read_sumo_file(const std::string& path, std::uint64_t max_bytes, const std::string& what);

/// read_sumo_file, but nullopt (no error) when the inflated text is above max_bytes: for a reader
/// that leaves such a file to SUMO as it is, as it leaves a plain file above the cap. `gzipped`,
/// when given, tells whether the file was compressed (a rewritten copy is compressed too).
std::optional<std::string> read_sumo_file_within(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                                                 bool* gzipped = nullptr);

/// `text` as a gzip file's bytes (what SUMO reads back as the text): for a rewritten copy of a
/// compressed input, which keeps its name. Throws InternalError if zlib fails.
std::string gzip_bytes(const std::string& text);

/// Line-by-line reading of a possibly compressed file, streaming (a city network can be hundreds
/// of MB): next() gives each line without its '\n' (and the first without a UTF-8 byte order mark).
class SumoFileLines {
public:
    /// Opens `path` (InputError naming it and `what` if it cannot be read or is not a regular file).
    SumoFileLines(const std::string& path, const std::string& what);
    ~SumoFileLines();
    SumoFileLines(const SumoFileLines&) = delete;
    SumoFileLines& operator=(const SumoFileLines&) = delete;
    /// The next line into `line`; false at the end. Throws InputError on a corrupt gzip stream.
    bool next(std::string& line);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The InputError text of the first of `files` that is gzip-compressed and does not inflate to its
/// end (truncated or corrupt), streamed; "" when none. For a SUMO load that failed: SUMO's
/// "unexpected end of input" names no file (a break-it review, a truncated .net.xml.gz).
std::string first_broken_gzip_file(const std::vector<std::string>& files);

}  // namespace l2d
