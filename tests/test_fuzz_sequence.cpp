// Fuzzing the dataset readers of rgbdgmm/io/sequence.hpp: each
// iteration writes a tiny valid sequence (SBM-RGBD, CDnet or a folder of
// images with depth and ground truth), damages it - mutated bytes, PNG, BMP
// and JPEG header fields set to boundary values (PNG chunks resealed so the
// decoder reaches them), files deleted, renamed, replaced by images of another
// size or type or by folders, garbage in temporalROI.txt - opens it and reads
// every frame. Each attempt must either give frames of the declared size and
// type, equal to the original where their files were left alone, or throw a
// std::exception; never crash, hang, or allocate what a header merely
// declares (the address space is capped; running out of it is a failure).
#include <doctest/doctest.h>

#include <rgbdgmm/io/sequence.hpp>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "address_space_cap.hpp"
#include "fuzz/mutate.hpp"

namespace fs = std::filesystem;
namespace io = rgbdgmm::io;
using namespace rgbdgmm_fuzz;

namespace {

constexpr int kWidth = 16, kHeight = 12, kFrames = 4;

/// A sequence as files in memory: path relative to the root -> bytes, and
/// the folders (a folder may also stand where a file was).
struct Tree {
    std::map<std::string, Bytes> files;
    std::set<std::string> dirs;
};

Bytes encode(const cv::Mat& m, const std::string& ext)
{
    std::vector<unsigned char> buf;
    REQUIRE(cv::imencode(ext, m, buf));
    return buf;
}

std::string numbered(const char* dir, const char* prefix, int n, int digits, const char* ext)
{
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s/%s%0*d%s", dir, prefix, digits, n, ext);
    return buf;
}

cv::Mat colour_frame(int n)
{
    cv::Mat m(kHeight, kWidth, CV_8UC3);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x * 16 + n * 40),
                                              static_cast<std::uint8_t>(y * 20),
                                              static_cast<std::uint8_t>((x + y) * 8 + n));
    return m;
}

cv::Mat depth_frame(int n)
{
    cv::Mat m(kHeight, kWidth, CV_16UC1);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>((x + y) % 7 == 0 ? 0 : 400 + x * 900 + y * 3000 + n);
    return m;
}

cv::Mat label_frame(int n)
{
    static const std::uint8_t labels[] = {0, 50, 85, 170, 255};
    cv::Mat m(kHeight, kWidth, CV_8UC1);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) m.at<std::uint8_t>(y, x) = labels[(x / 3 + y / 4 + n) % 5];
    return m;
}

Bytes text_bytes(const std::string& s) { return Bytes(s.begin(), s.end()); }

/// The three layouts, numbered as their datasets number them.
Tree sbm_seed()
{
    Tree t;
    t.dirs = {"input", "depth", "groundtruth"};
    for (int n = 1; n <= kFrames; ++n) {
        t.files[numbered("input", "in", n, 6, ".png")] = encode(colour_frame(n), ".png");
        t.files[numbered("depth", "d", n, 6, ".png")] = encode(depth_frame(n), ".png");
    }
    for (int n : {2, 4}) t.files[numbered("groundtruth", "gt", n, 6, ".png")] = encode(label_frame(n), ".png");
    t.files["ROI.bmp"] = encode(label_frame(0) != 0, ".bmp");
    t.files["temporalROI.txt"] = text_bytes("2 4\n");
    return t;
}

Tree cdnet_seed()
{
    Tree t;
    t.dirs = {"input", "groundtruth"};
    for (int n = 1; n <= kFrames; ++n) {
        t.files[numbered("input", "in", n, 6, ".jpg")] = encode(colour_frame(n), ".jpg");
        t.files[numbered("groundtruth", "gt", n, 6, ".png")] = encode(label_frame(n), ".png");
    }
    t.files["ROI.bmp"] = encode(label_frame(1) != 0, ".bmp");
    t.files["temporalROI.txt"] = text_bytes("1 3");
    return t;
}

/// Wallflower-like: rgb/b00010.bmp + depth/depth00010.png + gt/hand_segmented_00011.png.
Tree folder_seed()
{
    Tree t;
    t.dirs = {"rgb", "depth", "gt"};
    for (int n = 10; n < 10 + kFrames; ++n) {
        t.files[numbered("rgb", "b", n, 5, ".bmp")] = encode(colour_frame(n), ".bmp");
        t.files[numbered("depth", "depth", n, 5, ".png")] = encode(depth_frame(n), ".png");
    }
    for (int n : {11, 13}) t.files[numbered("gt", "hand_segmented_", n, 5, ".png")] = encode(label_frame(n), ".png");
    return t;
}

void write_tree(const fs::path& root, const Tree& t)
{
    fs::remove_all(root);
    fs::create_directories(root);
    for (const std::string& d : t.dirs) fs::create_directories(root / d);
    for (const auto& [rel, bytes] : t.files) {
        fs::create_directories((root / rel).parent_path());
        write_file(root / rel, bytes);
    }
}

// --- Damage ----------------------------------------------------------------

/// PNG's chunk checksum (the CRC-32 of zlib), bit by bit: chunks are small.
std::uint32_t crc32(const unsigned char* p, std::size_t n)
{
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

void put_be32(Bytes& b, std::size_t at, std::uint32_t v)
{
    for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<unsigned char>(v >> (24 - 8 * k));
}

bool is_png(const Bytes& b) { return b.size() >= 33 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G'; }

/// Rewrites every PNG chunk's CRC, so that libpng acts on a changed field
/// instead of refusing the chunk's checksum.
void reseal_png(Bytes& b)
{
    std::size_t at = 8;
    while (at + 12 <= b.size()) {
        const std::size_t len = (std::size_t{b[at]} << 24) | (std::size_t{b[at + 1]} << 16) |
                                (std::size_t{b[at + 2]} << 8) | b[at + 3];
        if (len > b.size() - at - 12) break;
        put_be32(b, at + 8 + len, crc32(b.data() + at + 4, len + 4));
        at += 12 + len;
    }
}

const std::uint32_t kDimensions[] = {0, 1, 15, 17, 255, 0x7FFF, 0x8000, 0xFFFF, 0x10000, 1u << 20, (1u << 20) + 1,
                                     1u << 26, 0x7FFFFFFF, 0x80000000u, 0xFFFFFFFFu};

/// A header field of a PNG (IHDR), BMP or JPEG (SOF) file set to a boundary value.
void damage_header(Bytes& b, Random& r)
{
    const auto dim = [&] { return kDimensions[r.below(std::size(kDimensions))]; };
    if (is_png(b)) {
        switch (r.below(4)) {
        case 0: put_be32(b, 16 + 4 * r.below(2), dim()); break;  // width or height
        case 1:                                                   // both: the largest allocations
            put_be32(b, 16, dim());
            put_be32(b, 20, dim());
            break;
        case 2: b[24] = static_cast<unsigned char>(std::size_t{1} << r.below(6)); break;  // bit depth 1..32
        default: b[25 + r.below(3)] = static_cast<unsigned char>(r.below(8)); break;  // colour type, method, interlace
        }
        reseal_png(b);
    } else if (b.size() >= 54 && b[0] == 'B' && b[1] == 'M') {
        static const std::size_t fields[] = {10, 18, 22, 28, 30};  // pixel offset, width, height, bpp, compression
        overwrite(b, fields[r.below(std::size(fields))], static_cast<std::int32_t>(dim()));
    } else if (b.size() > 4 && b[0] == 0xFF && b[1] == 0xD8) {
        for (std::size_t at = 2; at + 9 < b.size(); ++at)
            if (b[at] == 0xFF && (b[at + 1] == 0xC0 || b[at + 1] == 0xC2)) {
                const std::uint32_t v = dim();
                const std::size_t field = at + 5 + 2 * r.below(3);  // height, width, component count
                b[field] = static_cast<unsigned char>(v >> 8);
                b[field + 1] = static_cast<unsigned char>(v);
                break;
            }
    } else {
        mutate_bytes(b, r);
    }
}

/// An image of the wrong size, type or channel count, in the file's format.
Bytes other_image(const std::string& rel, Random& r)
{
    static const cv::Size sizes[] = {{kWidth + 1, kHeight}, {kWidth, kHeight - 1}, {1, 1}, {kHeight, kWidth}};
    static const int types[] = {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4};
    const cv::Size size = r.below(2) ? sizes[r.below(std::size(sizes))] : cv::Size(kWidth, kHeight);
    const int type = types[r.below(std::size(types))];
    cv::Mat m(size, type);
    // Equal channels half the time: 8-bit three-channel grey depth is accepted.
    if (r.below(2)) m.setTo(cv::Scalar::all(static_cast<double>(r.below(256))));
    else cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
    std::vector<unsigned char> buf;
    const std::string ext = fs::path(rel).extension().string();
    try {
        if (cv::imencode(ext.empty() ? ".png" : ext, m, buf)) return buf;
    } catch (const cv::Exception&) {  // the format cannot hold this type: png can
    }
    return encode(m, ".png");
}

std::string pick(const std::map<std::string, Bytes>& files, Random& r)
{
    auto it = files.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(r.below(files.size())));
    return it->first;
}

/// A new name for `rel` in its folder: another number, boundary numbers,
/// other digit counts, another extension, hidden, no number.
std::string renamed(const std::string& rel, Random& r)
{
    const fs::path p(rel);
    const std::string dir = p.parent_path().string();
    const std::string stem = p.stem().string();
    const std::string ext = p.extension().string();
    std::size_t digits_at = stem.size();
    while (digits_at > 0 && std::isdigit(static_cast<unsigned char>(stem[digits_at - 1]))) --digits_at;
    const std::string prefix = stem.substr(0, digits_at);
    static const char* const numbers[] = {"0", "5", "000000", "9", "2147483647", "2147483648", "99999999999999999999",
                                          "-1", "", "0x10", "1e3", "00000000000000000000002"};
    static const char* const exts[] = {".png", ".PNG", ".jpg", ".bmp", ".txt", "", ".png.bak"};
    std::string name;
    switch (r.below(4)) {
    case 0: name = prefix + numbers[r.below(std::size(numbers))] + ext; break;
    case 1: name = stem + exts[r.below(std::size(exts))]; break;
    case 2: name = "." + stem + ext; break;
    default: name = "x" + stem + ext; break;
    }
    return dir.empty() ? name : dir + "/" + name;
}

/// One damage to `t`; appends what it did to `log`.
void damage(Tree& t, Random& r, std::string& log)
{
    if (t.files.empty()) return;
    const std::string rel = pick(t.files, r);
    switch (r.below(9)) {
    case 0:
    case 1: {
        Bytes& b = t.files[rel];
        for (std::size_t k = 1 + r.below(4); k > 0; --k) mutate_bytes(b, r);
        const bool reseal = is_png(b) && r.below(2);
        if (reseal) reseal_png(b);
        log += "bytes of " + rel + (reseal ? " (resealed)" : "") + "; ";
        break;
    }
    case 2:
        damage_header(t.files[rel], r);
        log += "header of " + rel + "; ";
        break;
    case 3:
        t.files.erase(rel);
        log += "deleted " + rel + "; ";
        break;
    case 4: {
        const std::string to = renamed(rel, r);
        Bytes b = std::move(t.files[rel]);
        t.files.erase(rel);
        t.files[to] = std::move(b);
        log += "renamed " + rel + " to " + to + "; ";
        break;
    }
    case 5:
        t.files[rel] = other_image(rel, r);
        log += "other image as " + rel + "; ";
        break;
    case 6: {  // temporalROI.txt: garbage, a mutated text, or absent
        static const char* const texts[] = {"",          "1",         "4 2",         "-1 3",          "1 2 3",
                                            "1 x",       "1e3 2e3",   "0 2147483648", "2147483647 2147483647",
                                            "\n\n1\n2\n", "1,4",      "\x01\xff",     "99999999999999999999 1"};
        const std::string troi = "temporalROI.txt";
        if (r.below(2) && t.files.count(troi)) {
            for (std::size_t k = 1 + r.below(3); k > 0; --k) mutate_text(t.files[troi], r);
            log += "mutated temporalROI.txt; ";
        } else {
            const std::string text = texts[r.below(std::size(texts))];
            t.files[troi] = text_bytes(text);
            log += "temporalROI.txt = \"" + text + "\"; ";
        }
        break;
    }
    case 7: {  // a folder removed or a file replaced by a folder
        const std::string dir = fs::path(rel).parent_path().string();
        if (r.below(2) && !dir.empty()) {
            for (auto it = t.files.begin(); it != t.files.end();)
                it = it->first.rfind(dir + "/", 0) == 0 ? t.files.erase(it) : std::next(it);
            t.dirs.erase(dir);
            log += "removed folder " + dir + "; ";
        } else {
            t.files.erase(rel);
            t.dirs.insert(rel);
            log += "folder in place of " + rel + "; ";
        }
        break;
    }
    default: {  // a copy under a new name: extra frames, duplicate numbers
        const std::string to = renamed(rel, r);
        t.files[to] = t.files[rel];
        log += "copied " + rel + " to " + to + "; ";
        break;
    }
    }
    for (const auto& f : t.files) t.dirs.erase(f.first);  // a file written later replaces a folder
}

// --- Checks ----------------------------------------------------------------

bool same(const cv::Mat& a, const cv::Mat& b)
{
    return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0.0);
}

/// What reading the undamaged seed gave, by file.
struct Pristine {
    Tree tree;
    std::map<std::string, cv::Mat> images;  ///< relative path -> decoded colour, depth or labels
    cv::Mat roi;
    std::optional<rgbdgmm::eval::TemporalRoi> troi;
};

/// `rel` holds the same bytes as in the seed.
bool untouched(const Tree& damaged, const Pristine& p, const std::string& rel)
{
    const auto a = damaged.files.find(rel);
    const auto b = p.tree.files.find(rel);
    return a != damaged.files.end() && b != p.tree.files.end() && a->second == b->second;
}

std::string rel_path(const fs::path& file, const fs::path& root)
{
    return file.lexically_relative(root).generic_string();
}

/// Checks one frame a reader returned; "" when it is what the reader promises.
std::string check_frame(const io::FileSequence& s, int i, const io::FrameData& d, const fs::path& root,
                        const Tree& damaged, const Pristine& p)
{
    if (d.index != i || d.number != s.frame_number(i)) return "index or number wrong";
    if (d.colour.type() != CV_8UC3 || d.colour.size() != s.size()) return "colour of the wrong type or size";
    if (s.has_depth() ? d.depth.type() != CV_16UC1 || d.depth.size() != s.depth_size() : !d.depth.empty())
        return "depth of the wrong type or size";
    if (d.ground_truth.empty() == s.has_ground_truth(i))
        return "ground truth present where it should not be, or absent";
    if (!d.ground_truth.empty() && (d.ground_truth.type() != CV_8UC1 || d.ground_truth.size() != s.size()))
        return "ground truth of the wrong type or size";
    const io::FrameFiles& f = s.files(i);
    if (s.kind() != "folder") {  // in%06d: the number read must be the file's
        const std::string stem = f.colour.stem().string();
        if (stem.size() < 3 || std::stoll(stem.substr(2)) != d.number) return "frame number is not the file's";
    }
    const std::pair<const fs::path*, const cv::Mat*> parts[] = {
        {&f.colour, &d.colour}, {&f.depth, &d.depth}, {&f.ground_truth, &d.ground_truth}};
    for (const auto& [file, got] : parts) {
        if (file->empty()) continue;
        const std::string rel = rel_path(*file, root);
        if (!untouched(damaged, p, rel)) continue;
        const auto expected = p.images.find(rel);
        if (expected == p.images.end()) return "the undamaged " + rel + " read as a frame it is not";
        if (!same(*got, expected->second)) return "an undamaged file " + rel + " read differently";
    }
    return "";
}

/// Checks what open gave; "" when it is what the reader promises.
std::string check_sequence(const io::Sequence& s, const Tree& damaged, const Pristine& p)
{
    if (s.frame_count() < 1 || s.size().empty()) return "opened without frames or size";
    if (s.has_depth() == s.depth_size().empty()) return "depth size and has_depth disagree";
    if (!s.roi().empty()) {
        if (s.roi().type() != CV_8UC1 || s.roi().size() != s.size()) return "ROI of the wrong type or size";
        if (cv::countNonZero((s.roi() != 0) & (s.roi() != 255)) != 0) return "ROI not 0/255";
    }
    // Only the sbm and cdnet layouts read ROI.bmp and temporalROI.txt.
    const bool layout = s.kind() != "folder";
    if (layout && untouched(damaged, p, "ROI.bmp") && !same(s.roi(), p.roi))
        return "an undamaged ROI.bmp read differently";
    const bool troi_file = layout && damaged.files.count("temporalROI.txt") != 0;
    if (s.temporal_roi().has_value() != troi_file) return "temporal ROI present without the file, or dropped";
    if (s.temporal_roi() && (s.temporal_roi()->first < 0 || s.temporal_roi()->first > s.temporal_roi()->last))
        return "temporal ROI out of order";
    if (troi_file && untouched(damaged, p, "temporalROI.txt") &&
        (s.temporal_roi()->first != p.troi->first || s.temporal_roi()->last != p.troi->last))
        return "an undamaged temporalROI.txt read differently";
    return "";
}

/// The reader allocated beyond the cap: what a header declared, not what the file holds.
bool out_of_memory(const std::exception& e)
{
    const auto* cv_error = dynamic_cast<const cv::Exception*>(&e);
    return dynamic_cast<const std::bad_alloc*>(&e) != nullptr ||
           (cv_error != nullptr && cv_error->code == cv::Error::StsNoMem);
}

struct Counts {
    int opened = 0, refused_open = 0, frames = 0, refused_frames = 0;
};

using Opener = std::function<std::unique_ptr<io::Sequence>(const fs::path&, const io::ReadOptions&)>;

/// Opens the sequence at `root` and reads every frame, counting into `c`;
/// returns what was wrong ("" for nothing).
std::string open_and_read(const Opener& open, const fs::path& root, const io::ReadOptions& opt, const Tree& damaged,
                          const Pristine& p, Counts& c)
{
    std::unique_ptr<io::Sequence> s;
    try {
        s = open(root, opt);
    } catch (const std::exception& e) {
        if (out_of_memory(e)) return std::string("open allocated beyond the cap: ") + e.what();
        ++c.refused_open;
        return "";
    }
    ++c.opened;
    const auto* files = dynamic_cast<const io::FileSequence*>(s.get());
    if (files == nullptr) return "not a FileSequence";
    if (std::string problem = check_sequence(*s, damaged, p); !problem.empty()) return problem;
    for (int i = 0; i < s->frame_count(); ++i) {
        io::FrameData d;
        try {
            d = s->read(i);
        } catch (const std::exception& e) {
            if (out_of_memory(e)) return "read(" + std::to_string(i) + ") allocated beyond the cap: " + e.what();
            ++c.refused_frames;
            continue;
        }
        ++c.frames;
        if (std::string problem = check_frame(*files, i, d, root, damaged, p); !problem.empty())
            return "frame " + std::to_string(i) + ": " + problem;
    }
    try {
        s->read(s->frame_count());
        return "read past the end did not throw";
    } catch (const std::out_of_range&) {
    }
    return "";
}

/// Reads the undamaged seed once: every frame must read, and gives the images
/// later reads of undamaged files must equal.
Pristine read_pristine(const Tree& seed, const Opener& open, const fs::path& root)
{
    Pristine p;
    p.tree = seed;
    write_tree(root, seed);
    const auto s = open(root, io::ReadOptions{});
    const auto& files = dynamic_cast<const io::FileSequence&>(*s);
    REQUIRE(s->frame_count() == kFrames);
    for (int i = 0; i < kFrames; ++i) {
        const io::FrameData d = s->read(i);
        const io::FrameFiles& f = files.files(i);
        p.images[rel_path(f.colour, root)] = d.colour;
        if (!f.depth.empty()) p.images[rel_path(f.depth, root)] = d.depth;
        if (!f.ground_truth.empty()) p.images[rel_path(f.ground_truth, root)] = d.ground_truth;
    }
    p.roi = s->roi();
    p.troi = s->temporal_roi();
    return p;
}

/// Runs `iterations` damaged copies of `seed` through `openers` (one picked
/// per iteration). Returns the counts; FAILs on the first broken promise,
/// leaving the damaged sequence in <scratch>/rgbdgmm_fuzz_sequence_failure.
Counts fuzz(const char* layout, const Tree& seed, const std::vector<Opener>& openers, int iterations,
            std::uint64_t seed_value)
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // OpenCV logs each unreadable file
    const fs::path root = scratch_dir() / ("rgbdgmm_fuzz_sequence_" + std::to_string(::getpid()) + "_" + layout);
    const Pristine p = read_pristine(seed, openers.front(), root);
    Random r(seed_value);
    Counts c;
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{1} << 30);
    for (int i = 0; i < iterations; ++i) {
        Tree t = seed;
        std::string log;
        for (std::size_t k = 1 + r.below(3); k > 0; --k) damage(t, r, log);
        write_tree(root, t);
        io::ReadOptions opt;
        opt.allow_depth_size_mismatch = r.below(4) == 0;
        opt.depth_mm_per_8bit_unit = r.below(2) ? 16.0 : 1.0;
        const std::string problem = open_and_read(openers[r.below(openers.size())], root, opt, t, p, c);
        if (!problem.empty()) {
            const fs::path keep = scratch_dir() / "rgbdgmm_fuzz_sequence_failure";
            fs::remove_all(keep);
            fs::rename(root, keep);
            FAIL(std::string(layout) << " iteration " << i << ": " << problem << "\n  damage: " << log
                                     << "\n  kept in " << keep.string());
        }
    }
    fs::remove_all(root);
    MESSAGE(std::string(layout) << ": " << iterations << " damaged sequences, " << c.opened << " opened, "
                                << c.refused_open << " refused at open; " << c.frames << " frames read, "
                                << c.refused_frames << " refused");
    return c;
}

/// Both outcomes must occur, or the damage or the checks have stopped working.
void check_counts(const Counts& c)
{
    CHECK(c.refused_open > 0);
    CHECK(c.opened > 0);
    CHECK(c.refused_frames > 0);
    CHECK(c.frames > 0);
}

Opener by_detection()
{
    return [](const fs::path& root, const io::ReadOptions& o) { return io::open_sequence(root, o); };
}

}  // namespace

TEST_CASE("fuzz: SBM-RGBD sequences, damaged")
{
    const Opener sbm = [](const fs::path& root, const io::ReadOptions& o) { return io::open_sbm(root, o); };
    check_counts(fuzz("sbm", sbm_seed(), {sbm, by_detection()}, 10000, 101));
}

TEST_CASE("fuzz: CDnet sequences, damaged")
{
    const Opener cdnet = [](const fs::path& root, const io::ReadOptions& o) { return io::open_cdnet(root, o); };
    check_counts(fuzz("cdnet", cdnet_seed(), {cdnet, by_detection()}, 10000, 102));
}

TEST_CASE("fuzz: folders of images with depth and ground truth, damaged")
{
    const Opener folder = [](const fs::path& root, const io::ReadOptions& o) {
        return io::open_image_folder(root / "rgb", root / "depth", root / "gt", o);
    };
    check_counts(fuzz("folder", folder_seed(), {folder, by_detection()}, 10000, 103));
}

// Regressions the fuzzer found.

TEST_CASE("fuzz regression: an SBM-RGBD folder without input/ is refused, not read as a folder holding ROI.bmp")
{
    Tree t = sbm_seed();
    for (int n = 1; n <= kFrames; ++n) t.files.erase(numbered("input", "in", n, 6, ".png"));
    t.dirs.erase("input");
    const fs::path root = scratch_dir() / ("rgbdgmm_fuzz_sequence_" + std::to_string(::getpid()) + "_no_input");
    write_tree(root, t);
    CHECK_THROWS_WITH_AS(io::open_sequence(root), doctest::Contains("temporalROI.txt but no input/ folder"),
                         std::runtime_error);
    t.files.erase("temporalROI.txt");  // ROI.bmp alone tells the same
    write_tree(root, t);
    CHECK_THROWS_WITH_AS(io::open_sequence(root), doctest::Contains("ROI.bmp but no input/ folder"),
                         std::runtime_error);
    fs::remove_all(root);
}

TEST_CASE("fuzz regression: a PNG header declaring 32768x32768 is refused before it is allocated")
{
    const auto huge = [](Bytes b) {
        put_be32(b, 16, 32768);
        put_be32(b, 20, 32768);
        reseal_png(b);
        return b;
    };
    Tree t = sbm_seed();
    t.files["input/in000003.png"] = huge(t.files["input/in000003.png"]);
    t.files["depth/d000002.png"] = huge(t.files["depth/d000002.png"]);
    const fs::path root = scratch_dir() / ("rgbdgmm_fuzz_sequence_" + std::to_string(::getpid()) + "_huge");
    write_tree(root, t);
    // 2^30 pixels is within OpenCV's own limit: 3 GiB of colour, 2 GiB of depth.
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{1} << 30);
    const auto s = io::open_sbm(root);
    CHECK_NOTHROW(s->read(0));
    CHECK_NOTHROW(s->read(3));
    CHECK_THROWS_WITH_AS(s->read(1),
                         doctest::Contains("d000002.png declares 32768x32768 in its header, but the sequence's "
                                           "depth frames are 16x12"),
                         std::runtime_error);
    CHECK_THROWS_WITH_AS(s->read(2),
                         doctest::Contains("in000003.png declares 32768x32768 in its header, but the sequence's "
                                           "colour frames are 16x12"),
                         std::runtime_error);
    // The first frame, whose size nothing fixes yet: its bytes bound it.
    t.files["input/in000001.png"] = huge(t.files["input/in000001.png"]);
    write_tree(root, t);
    CHECK_THROWS_WITH_AS(io::open_sbm(root), doctest::Contains("bytes can hold; expected a complete PNG file"),
                         std::runtime_error);
    fs::remove_all(root);
}
