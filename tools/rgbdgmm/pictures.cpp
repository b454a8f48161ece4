#include "pictures.hpp"

#include <rgbdgmm/io/writer.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rgbdgmm_tool {

namespace {

constexpr int label_height = 20;
const cv::Scalar background_grey(48, 48, 48);
const cv::Scalar text_colour(235, 235, 235);

void put(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour, int thickness = 1)
{
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

cv::Mat na_panel(cv::Size size)
{
    cv::Mat out(size, CV_8UC3, cv::Scalar(70, 70, 70));
    put(out, "n/a", {size.width / 2 - 18, size.height / 2 + 6}, 0.6, text_colour);
    return out;
}

cv::Mat labelled(const cv::Mat& panel, const std::string& label)
{
    cv::Mat out(panel.rows + label_height, panel.cols, CV_8UC3, background_grey);
    panel.copyTo(out(cv::Rect(0, label_height, panel.cols, panel.rows)));
    put(out, label, {4, label_height - 6}, 0.45, text_colour);
    return out;
}

}  // namespace

cv::Mat colourise_depth(const cv::Mat& depth_mm, int max_mm)
{
    if (depth_mm.empty()) return {};
    cv::Mat scaled;
    // Near is warm: invert so 0 mm maps to the colour map's top.
    depth_mm.convertTo(scaled, CV_8U, -255.0 / max_mm, 255.0);
    cv::Mat out;
    cv::applyColorMap(scaled, out, cv::COLORMAP_JET);
    out.setTo(cv::Scalar(0, 0, 0), depth_mm == 0);
    return out;
}

cv::Mat mask_panel(const cv::Mat& mask, const cv::Mat& ground_truth, const cv::Mat& roi, cv::Size size)
{
    if (mask.empty()) return na_panel(size);
    cv::Mat out(mask.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    const bool with_gt = !ground_truth.empty();
    for (int y = 0; y < mask.rows; ++y) {
        const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
        const std::uint8_t* g = with_gt ? ground_truth.ptr<std::uint8_t>(y) : nullptr;
        const std::uint8_t* r = roi.empty() ? nullptr : roi.ptr<std::uint8_t>(y);
        cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < mask.cols; ++x) {
            const bool fg = m[x] > 127;
            cv::Scalar c(0, 0, 0);
            if (!with_gt) {
                if (fg) c = colour_tp;
                else if (m[x] != 0) c = cv::Scalar(110, 110, 110);
            } else if ((r && r[x] == 0) || g[x] == 85 || g[x] == 170) {
                if (fg) c = cv::Scalar(140, 140, 140);
            } else {
                const bool truth = g[x] > 127;
                if (fg && truth) c = colour_tp;
                else if (fg) c = colour_fp;
                else if (truth) c = colour_fn;
            }
            o[x] = cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2]));
        }
    }
    return out;
}

cv::Mat ground_truth_panel(const cv::Mat& ground_truth, cv::Size size)
{
    if (ground_truth.empty()) return na_panel(size);
    cv::Mat out(ground_truth.size(), CV_8UC3);
    for (int y = 0; y < ground_truth.rows; ++y) {
        const std::uint8_t* g = ground_truth.ptr<std::uint8_t>(y);
        cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < ground_truth.cols; ++x) {
            std::uint8_t v = 0;
            switch (g[x]) {
            case 255: v = 255; break;
            case 170: v = 150; break;
            case 85: v = 35; break;
            case 50: v = 80; break;
            default: v = g[x] > 127 ? 255 : 0; break;
            }
            o[x] = cv::Vec3b(v, v, v);
        }
    }
    return out;
}

cv::Mat mosaic(const MosaicInputs& in)
{
    const cv::Size size = in.colour.size();
    const cv::Mat depth = in.depth.empty() ? na_panel(size) : colourise_depth(in.depth);
    const cv::Mat panels[6] = {
        labelled(in.colour, "colour"),
        labelled(depth, "depth (near red, far blue)"),
        labelled(mask_panel(in.colour_mask, in.ground_truth, in.roi, size), "colour mask"),
        labelled(mask_panel(in.depth_mask, in.ground_truth, in.roi, size), "depth mask"),
        labelled(mask_panel(in.fused_mask, in.ground_truth, in.roi, size), in.fused_label),
        labelled(ground_truth_panel(in.ground_truth, size), "ground truth"),
    };
    const int pw = panels[0].cols, ph = panels[0].rows;
    const int title_h = 26, legend_h = 24;
    cv::Mat out(title_h + 2 * ph + legend_h, 3 * pw, CV_8UC3, background_grey);
    for (int i = 0; i < 6; ++i) panels[i].copyTo(out(cv::Rect((i % 3) * pw, title_h + (i / 3) * ph, pw, ph)));
    put(out, in.title, {6, 18}, 0.55, text_colour);
    int x = 6;
    const int y = title_h + 2 * ph + 6;
    const std::pair<const char*, cv::Scalar> legend[] = {
        {"true positive", colour_tp}, {"false positive", colour_fp}, {"false negative", colour_fn},
        {"not evaluated", cv::Scalar(140, 140, 140)}};
    for (const auto& [name, colour] : legend) {
        cv::rectangle(out, cv::Rect(x, y, 12, 12), colour, cv::FILLED);
        put(out, name, {x + 16, y + 11}, 0.42, text_colour);
        x += 30 + static_cast<int>(std::char_traits<char>::length(name)) * 8;
    }
    return out;
}

cv::Scalar series_colour(int index)
{
    // BGR: red, blue, green, purple, orange, grey - one per series the demo draws.
    static const cv::Scalar colours[] = {cv::Scalar(40, 40, 220), cv::Scalar(200, 110, 20), cv::Scalar(30, 150, 30),
                                         cv::Scalar(150, 40, 160), cv::Scalar(0, 140, 255), cv::Scalar(110, 110, 110)};
    constexpr int count = static_cast<int>(sizeof colours / sizeof colours[0]);
    return colours[index % count];
}

cv::Mat f1_plot(const std::string& title, const std::vector<Series>& series, cv::Size size)
{
    cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
    const int left = 60, right = 20, top = 34, bottom = 48;
    const cv::Rect area(left, top, size.width - left - right, size.height - top - bottom);
    int f0 = 0, f1 = 1;
    bool any = false;
    for (const Series& s : series)
        for (const auto& [f, v] : s.points) {
            (void)v;
            if (!any) f0 = f1 = f;
            f0 = std::min(f0, f);
            f1 = std::max(f1, f);
            any = true;
        }
    if (f1 <= f0) f1 = f0 + 1;
    auto px = [&](double frame) { return area.x + static_cast<int>(std::lround((frame - f0) / (f1 - f0) * area.width)); };
    auto py = [&](double f1v) { return area.y + area.height - static_cast<int>(std::lround(f1v * area.height)); };
    const cv::Scalar axis(0, 0, 0), grid(225, 225, 225), label(40, 40, 40);

    // Grid and y ticks: 0, 0.2, ..., 1.
    for (int i = 0; i <= 5; ++i) {
        const double v = i / 5.0;
        cv::line(img, {area.x, py(v)}, {area.x + area.width, py(v)}, grid, 1);
        cv::line(img, {area.x - 5, py(v)}, {area.x, py(v)}, axis, 1);
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.1f", v);
        put(img, buf, {area.x - 38, py(v) + 5}, 0.45, label);
    }
    // x ticks: a round step giving about 8 ticks.
    const double raw = (f1 - f0) / 8.0;
    const double mag = std::pow(10.0, std::floor(std::log10(std::max(raw, 1.0))));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    for (double t = std::ceil(f0 / step) * step; t <= f1 + 1e-9; t += step) {
        const int x = px(t);
        cv::line(img, {x, area.y}, {x, area.y + area.height}, grid, 1);
        cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 5}, axis, 1);
        const std::string s = std::to_string(static_cast<long long>(std::lround(t)));
        put(img, s, {x - 4 * static_cast<int>(s.size()), area.y + area.height + 20}, 0.45, label);
    }
    cv::rectangle(img, area, axis, 1);
    put(img, "frame", {area.x + area.width / 2 - 20, size.height - 8}, 0.5, label);
    // Rotated y label: drawn into a strip and turned.
    {
        cv::Mat strip(20, 40, CV_8UC3, cv::Scalar(255, 255, 255));
        put(strip, "F1", {8, 15}, 0.5, label);
        cv::Mat turned;
        cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
        turned.copyTo(img(cv::Rect(4, area.y + area.height / 2 - 20, turned.cols, turned.rows)));
    }
    put(img, title, {left, 22}, 0.6, axis);

    for (const Series& s : series) {
        bool have_prev = false;
        cv::Point prev;
        for (const auto& [f, v] : s.points) {
            if (!std::isfinite(v)) {
                have_prev = false;
                continue;
            }
            const cv::Point p(px(f), py(std::clamp(v, 0.0, 1.0)));
            if (have_prev) cv::line(img, prev, p, s.colour, 2, cv::LINE_AA);
            else cv::circle(img, p, 1, s.colour, cv::FILLED, cv::LINE_AA);
            prev = p;
            have_prev = true;
        }
    }
    // Legend, bottom right inside the axes.
    const int lw = 150, lh = 8 + 18 * static_cast<int>(series.size());
    const cv::Rect box(area.x + area.width - lw - 8, area.y + area.height - lh - 8, lw, lh);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
    for (std::size_t i = 0; i < series.size(); ++i) {
        const int y = box.y + 14 + 18 * static_cast<int>(i);
        cv::line(img, {box.x + 8, y - 4}, {box.x + 34, y - 4}, series[i].colour, 2, cv::LINE_AA);
        put(img, series[i].name, {box.x + 42, y}, 0.45, label);
    }
    return img;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image)
{
    rgbdgmm::io::detail::write_image_atomically(path, image);
}

MosaicVideo::~MosaicVideo()
{
    if (writer_.isOpened()) {
        writer_.release();
        std::error_code ec;
        std::filesystem::remove(tmp_, ec);  // not closed: leave nothing that looks complete
    }
}

void MosaicVideo::write(const cv::Mat& frame)
{
    if (!writer_.isOpened()) {
        tmp_ = path_;
        tmp_ += ".part.avi";
        size_ = frame.size();
        if (!writer_.open(tmp_.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, size_, true))
            throw std::runtime_error("cannot open " + tmp_.string() + " for writing an MJPG video");
    }
    if (frame.size() != size_) throw std::runtime_error("video frames must all have the same size");
    writer_.write(frame);
}

void MosaicVideo::close()
{
    if (!writer_.isOpened()) return;
    writer_.release();
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp_.string() + " to " + path_.string() + ": " + ec.message());
}

}  // namespace rgbdgmm_tool
