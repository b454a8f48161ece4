// A deterministic mutation fuzzer for the file readers (no libFuzzer): each
// iteration takes a seed file from tests/fuzz/corpus/<target>/, changes a few
// bytes the ways file corruption and hostile files do - bit flips, boundary
// integers and floats written over fields, truncation, insertion, deletion,
// repeated chunks and, for text, replaced number tokens and lines - and hands
// the result to the reader. The random sequence is fixed, so a failure
// reproduces; the failing input is written next to the test's temp files.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace rgbdgmm_fuzz {

using Bytes = std::vector<unsigned char>;

/// SplitMix64: a tiny generator with a fixed, platform-independent sequence.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next()
    {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform enough in [0, n) for n > 0.
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }

private:
    std::uint64_t state_;
};

template <class T>
void overwrite(Bytes& b, std::size_t at, T v)
{
    if (b.size() < sizeof(T)) return;
    std::memcpy(b.data() + std::min(at, b.size() - sizeof(T)), &v, sizeof(T));
}

/// One binary mutation of `b`.
inline void mutate_bytes(Bytes& b, Random& r)
{
    static const std::int32_t ints[] = {0, 1, -1, 2, 8, 9, 127, 128, 255, 8192, 65536, 1 << 26,
                                        std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
    static const std::uint64_t longs[] = {0, 1, std::uint64_t{1} << 62, std::uint64_t{1} << 63,
                                          std::numeric_limits<std::uint64_t>::max(), 0xFFFFFFFFull};
    static const unsigned char bytes[] = {0, 0x7f, 0x80, 0xff};
    static const float floats[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity(), -1.0f, -0.0f, 1e38f, 1e-45f, 2.0f};
    const std::size_t at = b.empty() ? 0 : r.below(b.size());
    switch (r.below(b.empty() ? 1 : 9)) {
    case 0: {  // insert 1..16 random bytes
        // Appended one by one: a loop over a vector of 1..16 bytes is
        // vectorised 32 bytes wide at -march=native, and GCC 12 then warns of
        // a write past its end (-Wstringop-overflow) that never happens.
        const std::size_t n = 1 + r.below(16);
        Bytes extra;
        extra.reserve(n);
        while (extra.size() < n) extra.push_back(static_cast<unsigned char>(r.next()));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), extra.begin(), extra.end());
        break;
    }
    case 1: b[at] ^= static_cast<unsigned char>(1u << r.below(8)); break;
    case 2: b[at] = bytes[r.below(std::size(bytes))]; break;
    case 3: overwrite(b, at & ~std::size_t{3}, ints[r.below(std::size(ints))]); break;
    case 4: overwrite(b, at, longs[r.below(std::size(longs))]); break;
    case 5: overwrite(b, at & ~std::size_t{3}, floats[r.below(std::size(floats))]); break;
    case 6: b.resize(at); break;  // truncate
    case 7: {                     // delete a range
        const std::size_t n = std::min(b.size() - at, 1 + r.below(32));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
    }
    default: {  // repeat a chunk
        const std::size_t n = std::min(b.size() - at, 1 + r.below(64));
        const Bytes chunk(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(r.below(b.size() + 1)), chunk.begin(), chunk.end());
        break;
    }
    }
}

/// One text mutation: a binary one, or a number token or a line replaced,
/// repeated or removed.
inline void mutate_text(Bytes& b, Random& r)
{
    static const char* const tokens[] = {"4294967296", "4294967616", "-2147483649", "2147483647", "-2147483648",
                                         "99999999999999999999", "0x1FFFFFFFF", "0500", "1e20", "1e308", "1e-320",
                                         "-1", "0", ".nan", ".inf", "-.inf", "nan", "\"640\"", "[", "]", "{", "}",
                                         ":", "- ", "!!opencv-matrix", "", "\n", "#", "'", "\"", "<", "</x>"};
    const std::size_t kind = r.below(4);
    if (kind < 2 || b.empty()) return mutate_bytes(b, r);
    std::string s(b.begin(), b.end());
    if (kind == 2) {  // a number token (or any spot) becomes a hostile one
        std::size_t at = s.find_first_of("0123456789", r.below(s.size()));
        if (at == std::string::npos) at = r.below(s.size());
        const std::size_t end = std::min(s.find_first_not_of("0123456789.e+-x", at), s.size());
        s.replace(at, end - at, tokens[r.below(std::size(tokens))]);
    } else {  // a whole line repeated or removed
        const std::size_t start = s.rfind('\n', r.below(s.size()));
        const std::size_t from = start == std::string::npos ? 0 : start + 1;
        const std::size_t to = std::min(s.find('\n', from) + 1, s.size());
        const std::string line = s.substr(from, to - from);
        if (r.below(2)) s.insert(r.below(s.size() + 1), line);
        else s.erase(from, to - from);
    }
    b.assign(s.begin(), s.end());
}

inline Bytes read_file(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_file(const std::filesystem::path& p, const Bytes& b)
{
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// Where mutants are written: memory-backed /dev/shm where there is one (a
/// disk file rewritten thousands of times is flushed each time on ext4).
inline std::filesystem::path scratch_dir()
{
    std::error_code ec;
    if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
    return std::filesystem::temp_directory_path();
}

/// The seed files of one target, in name order.
inline std::vector<std::filesystem::path> corpus(const std::string& target)
{
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(RGBDGMM_FUZZ_CORPUS) / target))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace rgbdgmm_fuzz
