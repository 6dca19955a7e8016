#pragma once
/// \file
/// \brief The compute device, chosen at run time ("cpu", "cuda", "cuda:N").

#include <c10/core/Device.h>

#include <string>

namespace trav::learning
{
    /// \brief Parses `name` into a device. \throws InputError naming `what` when it is not "cpu", "cuda" or
    /// "cuda:N", or CUDA is asked for and this LibTorch has no usable CUDA device.
    c10::Device selectDevice(const std::string &name, const std::string &what = "device");
}  // namespace trav::learning
