#include "bridge/sumo_file.h"

#include "common/error.h"
#include "common/input_file.h"

#include <zlib.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>

namespace l2d {
namespace {

/// Size limit [bytes] of a file SumoFileLines streams: only its regular-file check uses it.
constexpr std::uint64_t kMaxStreamedBytes = std::numeric_limits<std::uint64_t>::max();

std::string zlib_message(z_stream& z, int code) {
    return z.msg != nullptr ? std::string(z.msg) : "zlib error " + std::to_string(code);
}

}  // namespace

bool is_gzip_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<char, 2> magic{};
    if (!in.read(magic.data(), 2)) return false;
    return static_cast<unsigned char>(magic[0]) == 0x1f && static_cast<unsigned char>(magic[1]) == 0x8b;
}

std::string read_sumo_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
    std::optional<std::string> text = read_sumo_file_within(path, max_bytes, what);
    if (!text)
        throw InputError(path + ": " + what + " is above the limit of " + std::to_string(max_bytes) +
                         " bytes once uncompressed");
    return std::move(*text);
}

std::optional<std::string> read_sumo_file_within(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                                                 bool* gzipped) {
    // The magic bytes at the start of the file itself, as zlib (and SUMO) test them, before a UTF-8
    // byte order mark is dropped: a BOM followed by gzip bytes was inflated here while the streamed
    // reader read it as plain text (found by the sumo_file fuzz target).
    std::string raw = read_regular_file_bytes(path, max_bytes, what);
    const bool compressed = raw.size() >= 2 && static_cast<unsigned char>(raw[0]) == 0x1f &&
                            static_cast<unsigned char>(raw[1]) == 0x8b;
    if (gzipped != nullptr) *gzipped = compressed;
    if (!compressed) return without_utf8_bom(std::move(raw));
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw InternalError("zlib: inflateInit2 failed");  // 32: gzip header
    std::string text;
    std::array<char, 1 << 16> chunk{};
    z.next_in = reinterpret_cast<Bytef*>(raw.data());
    z.avail_in = static_cast<uInt>(raw.size());  // read_regular_file's callers cap far below 4 GiB
    for (;;) {
        z.next_out = reinterpret_cast<Bytef*>(chunk.data());
        z.avail_out = static_cast<uInt>(chunk.size());
        const int code = inflate(&z, Z_NO_FLUSH);
        if (code != Z_OK && code != Z_STREAM_END) {
            const std::string why = code == Z_BUF_ERROR ? "it ends before its compressed data does" : zlib_message(z, code);
            inflateEnd(&z);
            throw InputError(path + ": cannot read " + what + ": not a valid gzip file (" + why + ")");
        }
        text.append(chunk.data(), chunk.size() - z.avail_out);
        if (text.size() > max_bytes) {
            inflateEnd(&z);
            return std::nullopt;
        }
        if (code != Z_STREAM_END) continue;
        // Concatenated gzip members (gzip -c a b > ab.gz) are one text, as zlib's gzread and SUMO
        // read them; anything else after a member is ignored, as gzread ignores it.
        if (z.avail_in < 2 || z.next_in[0] != 0x1f || z.next_in[1] != 0x8b) break;
        inflateReset(&z);
    }
    inflateEnd(&z);
    return without_utf8_bom(std::move(text));
}

std::string gzip_bytes(const std::string& text) {
    z_stream z{};
    if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)  // 16: gzip
        throw InternalError("zlib: deflateInit2 failed");
    std::string out(deflateBound(&z, static_cast<uLong>(text.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = static_cast<uInt>(text.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int code = deflate(&z, Z_FINISH);
    deflateEnd(&z);
    if (code != Z_STREAM_END) throw InternalError("zlib: deflate did not finish (" + std::to_string(code) + ")");
    out.resize(out.size() - z.avail_out);
    return out;
}

struct SumoFileLines::Impl {
    gzFile file = nullptr;
    bool first = true;  // the first line: a UTF-8 byte order mark is dropped from it
    std::string path, what;
    std::array<char, 1 << 16> buffer{};
};

SumoFileLines::SumoFileLines(const std::string& path, const std::string& what) : impl_(std::make_unique<Impl>()) {
    check_regular_file(path, kMaxStreamedBytes, what);
    impl_->path = path;
    impl_->what = what;
    impl_->file = gzopen(path.c_str(), "rb");  // reads a file without gzip's magic bytes as it is
    if (impl_->file == nullptr) throw InputError(path + ": cannot open " + what);
    gzbuffer(impl_->file, 1 << 17);
}

SumoFileLines::~SumoFileLines() {
    if (impl_->file != nullptr) gzclose(impl_->file);
}

bool SumoFileLines::next(std::string& line) {
    line.clear();
    for (;;) {
        if (gzgets(impl_->file, impl_->buffer.data(), static_cast<int>(impl_->buffer.size())) == nullptr) {
            int code = Z_OK;
            const char* message = gzerror(impl_->file, &code);
            if (code != Z_OK && code != Z_STREAM_END)
                throw InputError(impl_->path + ": cannot read " + impl_->what + ": " + message);
            return !line.empty();
        }
        line += impl_->buffer.data();
        if (impl_->first) {
            impl_->first = false;
            line = without_utf8_bom(std::move(line));
        }
        if (!line.empty() && line.back() == '\n') {
            line.pop_back();
            return true;
        }
    }
}

std::string first_broken_gzip_file(const std::vector<std::string>& files) {
    for (const auto& file : files) {
        if (!is_gzip_file(file)) continue;
        try {
            SumoFileLines lines(file, "SUMO input file");
            for (std::string line; lines.next(line);) {
            }
        } catch (const InputError& e) {
            return e.what();
        }
    }
    return "";
}

}  // namespace l2d
