// Robustness: integers in cv::FileStorage files (the tool's
// --params file, calibration files) are checked as written. OpenCV keeps
// integers as int and wraps wider literals silently (history: 4294967796
// reads as 500), so the readers find such literals in the text first; a real
// where an integer belongs is range-checked before it becomes an int. Also
// what is not a file (a folder, a device), an empty file and a key given twice.
#include <doctest/doctest.h>

#include <rgbdgmm/opencv/calibration.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "params_file.hpp"

namespace {

std::string scratch(const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("rgbdgmm_robustness_yaml_" + name)).string();
}

/// The reader's error for a file holding `text` ("" when it reads it).
template <class Read>
std::string error_for(const std::string& name, const std::string& text, Read read)
{
    const std::string path = scratch(name);
    std::ofstream(path) << text;
    std::string what;
    try {
        read(path);
    } catch (const std::exception& e) {
        what = e.what();
    }
    std::remove(path.c_str());
    return what;
}

std::string params_error(const std::string& text, const std::string& ext = ".yml")
{
    return error_for("params" + ext, text, [](const std::string& p) { rgbdgmm_tool::read_params_file(p); });
}

const char* params_head = "%YAML:1.0\n---\ncolour:\n";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("params file: integers wider than int are refused, not wrapped")
{
    std::string e = params_error(std::string(params_head) + "   history: 4294967796\n");
    INFO(e);
    CHECK(contains(e, "'history' on line 4 = 4294967796 is out of range: expected an integer in [1, 2147483647]"));
    e = params_error(std::string(params_head) + "   shadowValue: 0x1FFFFFFFF\n");
    CHECK(contains(e, "'shadowValue' on line 4 = 0x1FFFFFFFF is out of range: expected an integer in [1, 254]"));
    // A real-valued key written as a wide integer (4294967312 reads as 16).
    e = params_error(std::string(params_head) + "   varThreshold: 4294967312\n");
    CHECK(contains(e, "'varThreshold' on line 4 = 4294967312 is beyond the integers cv::FileStorage holds"));
    e = params_error("{ \"colour\": { \"history\": -4294967296 } }\n", ".json");
    CHECK(contains(e, "'history' on line 1 = -4294967296 is out of range"));
    e = params_error(std::string(params_head) + "   history: 0500\n");
    CHECK(contains(e, "'history' on line 4 = 0500: a leading 0 makes cv::FileStorage read it as octal"));
}

TEST_CASE("params file: a real where an integer belongs is range-checked before it becomes an int")
{
    std::string e = params_error(std::string(params_head) + "   history: 1e20\n");
    INFO(e);
    CHECK(contains(e, "colour.history = 1e+20; expected a whole number in [1, 2147483647]"));
    e = params_error(std::string(params_head) + "   history: 2.5\n");
    CHECK(contains(e, "colour.history = 2.5; expected a whole number in [1, 2147483647]"));
    e = params_error(std::string(params_head) + "   shadowValue: 300.0\n");
    CHECK(contains(e, "colour.shadowValue = 300; expected a whole number in [1, 254]"));
    // In range, integral reals and plain integers are read as written.
    const std::string path = scratch("good.yml");
    std::ofstream(path) << params_head << "   history: 2147483647\n   shadowValue: 100.0\ndepth:\n   history: 7\n";
    const rgbdgmm::Params p = rgbdgmm_tool::read_params_file(path);
    std::remove(path.c_str());
    CHECK(p.colour.history == 2147483647);
    CHECK(p.colour.shadowValue == 100);
    CHECK(p.depth.history == 7);
}

TEST_CASE("calibration file: a width wider than int is refused, not wrapped")
{
    const rgbdgmm::Calibration c = rgbdgmm::kinect_v1_calibration();
    const std::string path = scratch("calibration.yml");
    rgbdgmm::write_calibration(path, c);
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::remove(path.c_str());
    const std::size_t at = text.find("width: 640");
    REQUIRE(at != std::string::npos);
    // 4294967616 = 2^32 + 320: read as 320 before.
    text.replace(at, 10, "width: 4294967616");
    const std::string e = error_for("calibration.yml", text, [](const std::string& p) { rgbdgmm::read_calibration(p); });
    INFO(e);
    CHECK(contains(e, "calibration file '"));
    CHECK(contains(e, "'width' on line"));
    CHECK(contains(e, "= 4294967616 is out of range: expected an integer in [1, 16384]"));
}

TEST_CASE("misread_integer finds the literals OpenCV would misread, and only those")
{
    using rgbdgmm::detail::misread_integer;
    CHECK(!misread_integer("a: 2147483647\nb: -2147483648\nc: 0x7fffffff\nd: 1e20\ne: 4294967296.0\n"));
    CHECK(!misread_integer("a: \"4294967296\"\nb: '99999999999'\n# 4294967296 in a comment\n<!-- 4294967296 -->\n"));
    CHECK(!misread_integer("a: 0\nb: 00\nc: 007\nd: -0\ne: 0.5\nf: [ 1, 2, 3 ]\nname: x4294967296\n"));
    CHECK(!misread_integer("%YAML:1.0\n---\nversion: \"1.0\"\nnote: don't 4294967296x\n"));

    auto m = misread_integer("a: 1\nb: [ 1, 2147483648 ]\n");
    REQUIRE(m);
    CHECK(m->line == 2);
    CHECK(m->key == "b");
    CHECK(m->literal == "2147483648");
    CHECK(!m->octal);
    m = misread_integer("<opencv_storage>\n<depth>\n  <width>4294967616</width></depth>");
    REQUIRE(m);
    CHECK(m->line == 3);
    CHECK(m->key == "width");
    m = misread_integer("{\"depth\": {\"width\": 640, \"height\": -2147483649}}");
    REQUIRE(m);
    CHECK(m->key == "height");
    CHECK(m->literal == "-2147483649");
    m = misread_integer("s: 'it''s'\nx: 99999999999999999999999\n");
    REQUIRE(m);
    CHECK(m->line == 2);
    m = misread_integer("x: 010\n");
    REQUIRE(m);
    CHECK(m->octal);
}

TEST_CASE("texts OpenCV's parser cannot read safely are refused before it sees them")
{
    // Both crashed OpenCV 4.6 (SIGSEGV) in the fuzz test: it reads past the
    // end after an attribute's '=', and a NUL byte ends the text for it.
    const auto calibration = [](const std::string& p) { rgbdgmm::read_calibration(p); };
    std::string e = error_for("cut.xml", "<?xml version=", calibration);
    CHECK(contains(e, "ends right after '='"));
    e = error_for("cut_attr.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n<rotation type_id=  \n", calibration);
    CHECK(contains(e, "ends right after '='"));
    const char nul[] = "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a t=\n\0\n</opencv_storage>\n";
    e = error_for("nul.xml", std::string(nul, sizeof nul - 1), calibration);
    CHECK(contains(e, "contains a NUL byte"));
    e = params_error("<?xml version=", ".xml");
    CHECK(contains(e, "ends right after '='"));
}

TEST_CASE("params and calibration files: a folder or a device is not a regular file, a missing one no such file")
{
    const std::string dir = scratch("a_folder");
    std::filesystem::create_directories(dir);
    const auto params_msg = [](const std::string& p) {
        try {
            rgbdgmm_tool::read_params_file(p);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const auto calibration_msg = [](const std::string& p) {
        try {
            rgbdgmm::read_calibration(p);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no runtime_error");
    };
    for (const auto& read : {std::function<std::string(const std::string&)>(params_msg),
                             std::function<std::string(const std::string&)>(calibration_msg)}) {
        std::string e = read(dir);
        INFO(e);
        CHECK(contains(e, dir + "' is not a regular file (a folder)"));
        CHECK_FALSE(contains(e, "no such file"));
        if (std::filesystem::is_character_file("/dev/null")) {
            e = read("/dev/null");
            CHECK(contains(e, "/dev/null' is not a regular file (a character device)"));
        }
        e = read(scratch("absent.yml"));
        CHECK(contains(e, "no such file"));
        e = read("");
        CHECK(contains(e, "an empty path"));
    }
    std::filesystem::remove(dir);
}

TEST_CASE("params and calibration files: an empty file is refused as empty, not with OpenCV's assertion")
{
    const auto calibration = [](const std::string& p) { rgbdgmm::read_calibration(p); };
    for (const char* text : {"", "\n  \n", "# nothing here\n", "%YAML:1.0\n---\n", "%YAML:1.0\n---\n# only a comment\n"}) {
        INFO("text: '" << text << "'");
        std::string e = error_for("empty.yml", text, calibration);
        CHECK(contains(e, "is empty"));
        CHECK(contains(e, "expected depth_unit_mm, depth, colour, rotation and translation"));
        CHECK_FALSE(contains(e, "Assertion"));
        e = params_error(text);
        CHECK(contains(e, "is empty"));
        CHECK(contains(e, "learningRate, augmentedDepthScale, spatialWindow, spatialKeep, colour, depth"));
        CHECK_FALSE(contains(e, "Assertion"));
    }
    for (const char* ext : {".json", ".xml"}) {
        CHECK(contains(params_error("", ext), "is empty"));
        CHECK(contains(error_for(std::string("empty") + ext, "", calibration), "is empty"));
    }
}

TEST_CASE("params and calibration files: a key given twice is refused, naming it")
{
    std::string e = params_error("%YAML:1.0\n---\nlearningRate: 0.1\nlearningRate: 0.2\n");
    CHECK(contains(e, "learningRate is given twice"));
    e = params_error("%YAML:1.0\n---\ncolour:\n   history: 100\n   varMin: 2\n   history: 200\n");
    CHECK(contains(e, "colour.history is given twice"));
    e = params_error("%YAML:1.0\n---\ndepth:\n   varMax: 900\ndepth:\n   varMax: 800\n");
    CHECK(contains(e, "depth is given twice"));
    e = params_error("%YAML:1.0\n---\ncolour:\n   history: 100\ncolor:\n   history: 200\n");
    CHECK(contains(e, "both colour and color"));
    e = params_error("{\"colour\": {\"varInit\": 10, \"varInit\": 11}}", ".json");
    CHECK(contains(e, "colour.varInit is given twice"));

    const auto calibration = [](const std::string& p) { rgbdgmm::read_calibration(p); };
    std::string good = rgbdgmm::calibration_yaml(rgbdgmm::kinect_v1_calibration());
    REQUIRE(error_for("good.yml", good, calibration).empty());
    e = error_for("dup_top.yml", good + "depth_unit_mm: 10.\n", calibration);
    CHECK(contains(e, "'depth_unit_mm' is given twice"));
    std::string twice_fx = good;
    const std::size_t fx = twice_fx.find("   fx:");
    REQUIRE(fx != std::string::npos);
    twice_fx.insert(fx, "   fx: 1.\n");
    e = error_for("dup_fx.yml", twice_fx, calibration);
    CHECK(contains(e, "'depth.fx' is given twice"));
}
