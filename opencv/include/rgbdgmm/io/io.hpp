// rgbdgmm/io/io.hpp - the dataset readers and writers in one include (OpenCV).
#pragma once

#include <rgbdgmm/io/sequence.hpp>
#include <rgbdgmm/io/writer.hpp>
