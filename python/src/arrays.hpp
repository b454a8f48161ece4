// python/src/arrays.hpp - numpy arrays as cv::Mat frames and cv::Mats as numpy
// arrays, for the module's translation units.
//
// A frame argument is checked for dtype (TypeError) and shape (ValueError),
// each message naming what was expected. A frame whose rows are each
// contiguous (C-contiguous, or rows cut from a larger image, e.g. a[10:50, 20:80])
// is wrapped in place, the row stride kept; any other layout (a column step,
// reversed channels, negative strides, a misaligned buffer) is copied to a
// C-contiguous array first. Either way the model sees the same pixels.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

namespace rgbdgmm_python {

namespace py = pybind11;

/// A cv::Mat over a numpy buffer, and the array that owns that buffer (the
/// argument itself, or its contiguous copy): keep it while the Mat is used.
struct Frame {
    cv::Mat mat;
    py::array owner;
};

inline std::string shape_text(const py::array& a)
{
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

inline std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// Whether cv::Mat can address `a` as it lies: every row contiguous, rows
/// at a positive stride that is a multiple of the element size, the data aligned.
inline bool rows_contiguous(const py::array& a, int channels)
{
    const py::ssize_t item = a.itemsize();
    const py::ssize_t pixel = item * channels;
    if (reinterpret_cast<std::uintptr_t>(a.data()) % static_cast<std::uintptr_t>(item) != 0) return false;
    if (a.ndim() == 3 && a.strides(2) != item) return false;
    if (a.shape(1) > 1 && a.strides(1) != pixel) return false;
    return a.shape(0) == 1 || (a.strides(0) >= pixel * a.shape(1) && a.strides(0) % item == 0);
}

/// `a` (dtype and shape already checked) as a cv::Mat of `type`.
template <class T>
Frame wrap(const py::array& a, int type)
{
    const int channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
    Frame f;
    f.owner = rows_contiguous(a, channels) ? a : py::array_t<T, py::array::c_style>(a);
    const py::ssize_t step = f.owner.shape(0) > 1 ? f.owner.strides(0) : f.owner.shape(1) * f.owner.itemsize() * channels;
    // cv::Mat takes a non-const pointer; the subtractors only read frames.
    f.mat = cv::Mat(static_cast<int>(f.owner.shape(0)), static_cast<int>(f.owner.shape(1)), type,
                    const_cast<void*>(f.owner.data()), static_cast<std::size_t>(step));
    return f;
}

inline void check_not_empty(const py::array& a, const char* what, const char* expected)
{
    if (a.size() == 0)
        throw py::value_error(std::string("rgbdgmm: empty ") + what + " (shape " + shape_text(a) + "); expected " +
                              expected);
}

inline void check_side(const py::array& a, const char* what)
{
    constexpr py::ssize_t limit = 1 << 20;  // far beyond any camera; keeps int sizes and strides in range
    if (a.shape(0) > limit || a.shape(1) > limit)
        throw py::value_error(std::string("rgbdgmm: ") + what + " of shape " + shape_text(a) +
                              "; expected sides of at most " + std::to_string(limit));
}

/// A colour frame: uint8 (H, W, 3) BGR, or (H, W) grey where `grey_too`.
inline Frame colour_frame(const py::array& a, bool grey_too)
{
    const char* expected = grey_too ? "uint8 (H, W, 3) BGR or uint8 (H, W) grey" : "uint8 (H, W, 3) BGR";
    if (!py::isinstance<py::array_t<std::uint8_t>>(a))
        throw py::type_error("rgbdgmm: colour frame of dtype " + dtype_text(a) + "; expected " + expected);
    const bool bgr = a.ndim() == 3 && a.shape(2) == 3;
    const bool grey = grey_too && a.ndim() == 2;
    if (!bgr && !grey)
        throw py::value_error("rgbdgmm: colour frame of shape " + shape_text(a) + "; expected " + expected);
    check_not_empty(a, "colour frame", expected);
    check_side(a, "colour frame");
    return wrap<std::uint8_t>(a, bgr ? CV_8UC3 : CV_8UC1);
}

/// A depth frame: uint16 (H, W) millimetres or float32 (H, W) metres.
inline Frame depth_frame(const py::array& a)
{
    const char* expected = "uint16 (H, W) millimetres or float32 (H, W) metres";
    const bool mm = py::isinstance<py::array_t<std::uint16_t>>(a);
    if (!mm && !py::isinstance<py::array_t<float>>(a))
        throw py::type_error("rgbdgmm: depth frame of dtype " + dtype_text(a) + "; expected " + expected);
    if (a.ndim() != 2) throw py::value_error("rgbdgmm: depth frame of shape " + shape_text(a) + "; expected " + expected);
    check_not_empty(a, "depth frame", expected);
    check_side(a, "depth frame");
    return mm ? wrap<std::uint16_t>(a, CV_16UC1) : wrap<float>(a, CV_32FC1);
}

/// A one-byte-per-pixel plane (a mask, ground truth, a region of interest):
/// uint8 (H, W).
inline Frame byte_plane(const py::array& a, const char* what)
{
    if (!py::isinstance<py::array_t<std::uint8_t>>(a))
        throw py::type_error(std::string("rgbdgmm: ") + what + " of dtype " + dtype_text(a) + "; expected uint8 (H, W)");
    if (a.ndim() != 2)
        throw py::value_error(std::string("rgbdgmm: ") + what + " of shape " + shape_text(a) + "; expected uint8 (H, W)");
    check_side(a, what);
    return wrap<std::uint8_t>(a, CV_8UC1);
}

/// A numpy array that owns `m`'s buffer (no copy); None for an empty Mat,
/// as cv2 returns for an empty output.
inline py::object to_array(cv::Mat m)
{
    if (m.empty()) return py::none();
    if (m.dims != 2) throw std::runtime_error("rgbdgmm: a result image of " + std::to_string(m.dims) + " dimensions");
    py::dtype dtype;
    switch (m.depth()) {
    case CV_8U: dtype = py::dtype::of<std::uint8_t>(); break;
    case CV_16U: dtype = py::dtype::of<std::uint16_t>(); break;
    case CV_32F: dtype = py::dtype::of<float>(); break;
    default: throw std::runtime_error("rgbdgmm: a result image of type " + cv::typeToString(m.type()));
    }
    auto* held = new cv::Mat(std::move(m));
    py::capsule owner(held, [](void* p) { delete static_cast<cv::Mat*>(p); });
    const py::ssize_t rows = held->rows, cols = held->cols, channels = held->channels();
    const py::ssize_t elem = static_cast<py::ssize_t>(held->elemSize1());
    const py::ssize_t step = static_cast<py::ssize_t>(held->step[0]);
    if (channels == 1) return py::array(dtype, {rows, cols}, {step, elem}, held->data, owner);
    return py::array(dtype, {rows, cols, channels}, {step, elem * channels, elem}, held->data, owner);
}

/// Whether `path` is a path argument: str, bytes or os.PathLike (what
/// os.fsencode takes).
inline bool is_path(const py::handle& path)
{
    return py::isinstance<py::str>(path) || py::isinstance<py::bytes>(path) || py::hasattr(path, "__fspath__");
}

/// A path argument as the file system's bytes (os.fsencode: a str in the
/// file system encoding, bytes as they are), so that b"x.state" names the
/// file x.state and a name that is not UTF-8 still reaches the file.
/// TypeError for any other type, ValueError for an embedded NUL (which would
/// cut the name short), as open() does; `what` names the argument's user.
inline std::string path_text(const py::object& path, const char* what)
{
    if (!is_path(path))
        throw py::type_error(std::string("rgbdgmm: ") + what + ": path of type " +
                             py::str(py::type::of(path)).cast<std::string>() + "; expected str, bytes or os.PathLike");
    std::string text = py::module_::import("os").attr("fsencode")(path).cast<std::string>();
    if (text.find('\0') != std::string::npos)
        throw py::value_error(std::string("rgbdgmm: ") + what + ": path with an embedded NUL byte: " +
                              py::repr(path).cast<std::string>());
    return text;
}

}  // namespace rgbdgmm_python
