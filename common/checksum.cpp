#include "common/checksum.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace l2d {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state) {
    std::uint64_t hash = state;
    for (unsigned char byte : bytes) {
        hash ^= byte;
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

bool fnv1a64_file(const std::string& path, std::uint64_t& hash, std::uint64_t& size) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    hash = kFnv1a64Offset;
    size = 0;
    char buf[1 << 16];
    while (in) {
        in.read(buf, sizeof buf);
        const std::streamsize n = in.gcount();
        hash = fnv1a64(std::string_view(buf, static_cast<std::size_t>(n)), hash);
        size += static_cast<std::uint64_t>(n);
    }
    return !in.bad();
}

std::string hex16(std::uint64_t value) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
    return buf;
}

std::string fnv1a64_hex(std::string_view bytes) { return hex16(fnv1a64(bytes)); }

bool checksum_line_of(const std::string& path, const std::string& name, std::string& line) {
    std::uint64_t hash = 0, size = 0;
    if (!fnv1a64_file(path, hash, size)) return false;
    line = "fnv1a64 " + hex16(hash) + " " + std::to_string(size) + " " + name;
    return true;
}

bool parse_checksum_line(const std::string& line, ChecksumLine& out) {
    std::istringstream f(line);
    std::string algo;
    unsigned long long size = 0;
    if (!(f >> algo >> out.hex >> size) || algo != "fnv1a64" || out.hex.size() != 16) return false;
    out.size = size;
    std::getline(f, out.name);
    if (out.name.size() < 2 || out.name[0] != ' ') return false;
    out.name.erase(0, 1);
    return true;
}

}  // namespace l2d
