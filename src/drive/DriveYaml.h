#pragma once
/// \file
/// \brief Internal helpers of trav::drive: drive.yaml to DriveSpec and back.

#include "trav/drive/DriveSpec.h"

#include <string>

namespace trav::drive::detail
{
    /// \brief Reads and validates drive.yaml. Messages: "<path>: <field>: <why>".
    /// \throws InputError naming the file and the field.
    DriveSpec readDriveYaml(const std::string &path);

    /// \brief The drive.yaml text of a (valid) spec; readDriveYaml() reads it back to the same spec.
    std::string driveYamlText(const DriveSpec &spec);
}  // namespace trav::drive::detail
