#pragma once
/// \file
/// \brief Reading an image file, the one way trav does it: every reader of maps, drives, BEVs, predictions
/// and labels comes through here, so each gets the same checks and messages.

#include <opencv2/core/mat.hpp>

#include <string>

namespace trav::io
{
    /// \brief Decodes the image at \p path with cv::imread's \p imread_flags. Before decoding it checks that
    /// the path is a regular file and that the image's header declares at most limits::kMaxImagePixels pixels
    /// (trav/core/InputLimits.h); any failure, decoding included, is an InputError naming \p what.
    cv::Mat readImage(const std::string &path, int imread_flags, const std::string &what);
}  // namespace trav::io
