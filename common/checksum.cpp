#include "common/checksum.h"

#include <cstdio>
#include <fstream>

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

std::string fnv1a64_hex(std::string_view bytes) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
    return buf;
}

}  // namespace l2d
