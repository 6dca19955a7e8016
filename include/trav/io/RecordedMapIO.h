#pragma once
/// \file
/// \brief trav's own map files (`format: trav-map/1`), and loadMap(), which reads any map file trav knows.
///
/// A recorded map is a map_server YAML (so ROS tools can open it) with an extra `trav:` block:
///
/// ```yaml
/// image: "offroad.pgm"            # trinary PGM (or PNG): lethal 0, unobserved 205, other observed 254
/// mode: trinary
/// resolution: 0.2                 # [m per cell]
/// origin: [0.0, 0.0, 0.0]         # lower-left corner of the lower-left cell [m], yaw 0
/// negate: 0
/// occupied_thresh: 0.65
/// free_thresh: 0.196
/// trav:
///   format: trav-map/1
///   probability: "offroad_probability.png"  # 16-bit grey PNG
///   lethal: "offroad_lethal.png"            # 8-bit grey PNG
/// ```
///
/// - `probability`: per pixel round(p * 65534) for an observed cell (p in [0, 1], stored to within
///   7.7e-6, a step of 1.5e-5), 65535 for an unobserved cell.
/// - `lethal`: 255 for a lethal cell, 0 otherwise (only observed cells may be lethal).
/// - All images have the same size; image row 0 is the top row (highest y), as in map_server maps.
///   Relative file names are resolved against the YAML's folder. The trinary image is for ROS tools and
///   is not read back by loadRecordedMap().

#include "trav/core/TraversabilityMap.h"

#include <string>

namespace trav::io
{
    /// \brief The value of `trav.format` this version reads and writes.
    inline constexpr const char *kRecordedMapFormat = "trav-map/1";

    /// \brief Options of saveRecordedMap().
    struct RecordedMapSave
    {
        /// Write the trinary image as `<stem>.png` (8-bit grey, compressed; map_server reads PNG too)
        /// instead of `<stem>.pgm` (uncompressed: one byte per cell). Use it for maps kept in a repository.
        bool trinary_png = false;
    };

    /// \brief Writes a recorded map: the trinary image `<stem>.pgm` (or `<stem>.png`),
    /// `<stem>_probability.png`, `<stem>_lethal.png` next to `yaml_path` (stem = `yaml_path` without its
    /// extension) and the YAML naming them.
    ///
    /// All four files are written atomically, the YAML last; on failure none is created or changed.
    /// \throws InputError naming the path when it cannot be written.
    void saveRecordedMap(const TraversabilityMap &map, const std::string &yaml_path,
                         const RecordedMapSave &options = {});

    /// \brief Reads a recorded map.
    ///
    /// Round trip with saveRecordedMap(): geometry and both masks exact, probability within 1e-5.
    /// \throws InputError naming the file and the field or pixel: any error of loadMapServerYaml(), a
    /// missing or malformed `trav:` block, an unsupported `trav.format`, a missing, unreadable or corrupt
    /// image, a probability image that is not 16-bit single-channel, a lethal image that is not 8-bit
    /// single-channel or holds values other than 0 and 255, images of different sizes, a lethal
    /// unobserved cell.
    TraversabilityMap loadRecordedMap(const std::string &yaml_path);

    /// \brief True when `yaml_path` is a YAML file with a `trav:` block (a recorded map).
    /// \throws InputError when the file cannot be read or parsed as YAML.
    bool isRecordedMap(const std::string &yaml_path);

    /// \brief Reads any map file trav knows, by its kind:
    /// - a path ending in `.map` (any case): a MovingAI map, loadMovingAiMap() with its defaults
    ///   (1 m cells, origin (0, 0));
    /// - a YAML with a `trav:` block: loadRecordedMap();
    /// - any other YAML: a nav2 map_server map, loadMapServerMap() with its defaults.
    /// \throws InputError as the chosen reader does.
    TraversabilityMap loadMap(const std::string &path);
}  // namespace trav::io
