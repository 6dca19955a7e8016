#pragma once
/// \file
/// \brief nav2 map_server maps (a YAML file naming an image): reading them exactly as nav2's map_server
/// does, converting them to traversability maps, and writing traversability maps in that format.
///
/// The interpretation follows nav2_map_server's `map_io.cpp` (`loadMapYaml`, `loadMapFromFile`,
/// `saveMapToFile`) with GraphicsMagick at 16-bit quantum depth (the Debian/Ubuntu build):
///
/// - **shade** of a pixel (0 = black, 1 = white): the mean of its red, green and blue channels divided by
///   the channel maximum (a grey image has R = G = B). In Trinary mode an image with an alpha channel
///   averages in its alpha as a fourth channel (alpha = 1 opaque), i.e. shade = (R + G + B + A) / 4.
///   16-bit images use 65535 as maximum, 8-bit ones 255.
/// - **occ** = negate ? shade : 1 - shade (by default dark pixels are occupied).
/// - **Trinary**: occupied_thresh < occ -> 100; occ < free_thresh -> 0; otherwise -1 (unknown).
/// - **Scale**: a pixel that is not fully opaque -> -1; occupied_thresh < occ -> 100;
///   occ < free_thresh -> 0; otherwise rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100)
///   (rint rounds half to even).
/// - **Raw**: v = round(shade * 255) (negate and thresholds unused); v in [0, 100] -> v, else -1.
/// - **rows**: image row 0 (the top) is the row of highest y; the map origin is the lower-left corner of
///   the lower-left pixel. Cell (x, y) is image column x, image row (height - 1 - y).
///
/// OccupancyGrid values are nav2's: -1 unknown, 0 free, 100 occupied, 1..99 in between (Scale mode).

#include "trav/core/GridGeometry.h"
#include "trav/core/TraversabilityMap.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace trav::io
{
    /// \brief How map_server turns a pixel's shade into an occupancy value (see the file comment).
    enum class MapMode
    {
        Trinary,  ///< occupied / free / unknown by two thresholds (nav2's default)
        Scale,    ///< like Trinary, but values between the thresholds scale to 1..99; alpha < 1 is unknown
        Raw       ///< the pixel value itself is the occupancy (0..100), anything else unknown
    };

    /// \brief The YAML spelling of a mode: "trinary", "scale" or "raw".
    const char *toString(MapMode mode);

    /// \brief nav2's occupancy value of an unknown cell.
    constexpr std::int8_t kOccupancyUnknown = -1;
    /// \brief nav2's occupancy value of a free cell.
    constexpr std::int8_t kOccupancyFree = 0;
    /// \brief nav2's occupancy value of an occupied cell (1..99 lie in between, Scale mode).
    constexpr std::int8_t kOccupancyOccupied = 100;

    /// \brief The contents of a map_server YAML file, validated.
    ///
    /// Keys (as nav2's loadMapYaml): `image`, `resolution`, `origin` ([x, y, yaw]), `negate` (an integer,
    /// non-zero = true, or a boolean), `occupied_thresh`, `free_thresh` are required; `mode` is optional
    /// (default trinary, case-insensitive). Other keys are ignored.
    struct MapServerMetadata
    {
        std::string yaml_path;            ///< the YAML file this was read from (for messages)
        std::string image;                ///< image path; a relative `image` is resolved against the YAML's folder
        double resolution = 0.05;         ///< edge length of a cell [m], > 0
        Eigen::Vector2d origin{0, 0};     ///< lower-left corner of the lower-left pixel [m]
        double origin_yaw = 0.0;          ///< rotation of the map [rad]; always 0 (rotated maps are refused)
        bool negate = false;              ///< true: white is occupied, black free
        double occupied_thresh = 0.65;    ///< occ above this is occupied, in [0, 1]
        double free_thresh = 0.196;       ///< occ below this is free, in [0, 1], < occupied_thresh
        MapMode mode = MapMode::Trinary;  ///< how shades become occupancy values
    };

    /// \brief Reads and validates a map_server YAML file (the image itself is not read).
    /// \throws InputError naming the file and the field, and why: unreadable or malformed YAML, a missing
    /// key, a wrong type, a non-finite number, resolution <= 0, origin not [x, y, yaw], a non-zero yaw
    /// (rotated maps are not supported), thresholds outside [0, 1] or free_thresh >= occupied_thresh, an
    /// unknown mode, an empty image name.
    MapServerMetadata loadMapServerYaml(const std::string &yaml_path);

    /// \brief A layer of nav2 occupancy values (-1, 0..100) indexed (x, y) like the map layers.
    using OccupancyLayer = Eigen::Array<std::int8_t, Eigen::Dynamic, Eigen::Dynamic>;

    /// \brief An occupancy grid as nav2's map_server publishes it: geometry plus values (-1, 0..100).
    struct OccupancyGrid
    {
        GridGeometry geometry;  ///< size = the image's; resolution and origin from the YAML
        OccupancyLayer values;  ///< element (x, y) is cell (x, y)
    };

    /// \brief nav2's occupancy value of one pixel (see the file comment).
    /// \param shade brightness in [0, 1] as nav2 computes it (Trinary mode: alpha averaged in)
    /// \param opaque whether the pixel's alpha is fully opaque (only Scale mode looks at it)
    std::int8_t occupancyFromShade(double shade, bool opaque, const MapServerMetadata &metadata);

    /// \brief Reads a map_server map (YAML and image) into nav2's occupancy values, exactly as nav2 does.
    /// \throws InputError for a bad YAML (see loadMapServerYaml()) or a missing, unreadable or corrupt
    /// image (the message names the image path and the YAML). PGM/PPM files with a maxval other than 255
    /// or 65535 are refused (nav2 rescales them, OpenCV would not).
    OccupancyGrid loadMapServerOccupancy(const std::string &yaml_path);

    /// \brief How occupancy values become traversability (loadMapServerMap(), occupancyToTraversability()).
    struct MapServerImport
    {
        /// Occupancy values >= this are lethal (in 1..100; 100 = only occupied cells, like nav2's static
        /// layer `lethal_cost_threshold`).
        int lethal_threshold = 100;
        /// true: unknown (-1) cells are unobserved; false: they are observed and free (p = 1), like nav2's
        /// `track_unknown_space: false`.
        bool track_unknown = true;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief Converts occupancy values to a traversability map.
    ///
    /// Mapping (defaults): -1 (unknown) -> unobserved; v >= lethal_threshold (100) -> observed, lethal,
    /// p = 0; 0 <= v < lethal_threshold -> observed, not lethal, p = 1 - v / 100 (so free 0 -> p = 1).
    /// \throws InputError for invalid options or values outside -1..100.
    TraversabilityMap occupancyToTraversability(const OccupancyGrid &grid, const MapServerImport &import = {});

    /// \brief Reads a map_server map as a traversability map: loadMapServerOccupancy() then
    /// occupancyToTraversability().
    /// \throws InputError as those do.
    TraversabilityMap loadMapServerMap(const std::string &yaml_path, const MapServerImport &import = {});

    /// \brief The occupancy values saveMapServerMap() writes in Scale mode: unobserved -> -1; lethal ->
    /// 100; observed, not lethal -> min(99, round(100 (1 - p))) (capped so that it does not read back as
    /// lethal).
    OccupancyGrid occupancyFromTraversability(const TraversabilityMap &map);

    /// \brief Options of saveMapServerMap().
    struct MapServerSave
    {
        /// Trinary: an 8-bit PGM, lethal -> 0 (black), unobserved -> 205, every other observed cell ->
        /// 254 (free; p is not kept); YAML occupied_thresh 0.65, free_thresh 0.196, negate 0 (the ROS
        /// map_saver's classic values, which read 205 back as unknown).
        /// Scale: an 8-bit RGBA PNG of occupancyFromTraversability(): grey round(255 (100 - v) / 100),
        /// unobserved transparent (alpha 0); YAML mode scale, free_thresh 0, occupied_thresh 1, negate 0,
        /// so that nav2 reads every v back exactly and p comes back to within 0.005 (p < 0.005 on a
        /// non-lethal cell comes back as 0.01).
        /// Raw is not supported.
        MapMode mode = MapMode::Trinary;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief Writes a traversability map as a map_server map: `<yaml stem>.pgm` (Trinary) or
    /// `<yaml stem>.png` (Scale) next to `yaml_path`, and the YAML naming it (relative file name).
    ///
    /// Round trip: loadMapServerMap() of the result gives the same geometry and the same unobserved and
    /// lethal cells; Trinary gives p = 1 on every other observed cell, Scale the quantised p (see
    /// MapServerSave). Both files are written atomically (image first, YAML last); on failure neither is
    /// created or changed.
    /// \throws InputError naming the path when it cannot be written, or for invalid options.
    void saveMapServerMap(const TraversabilityMap &map, const std::string &yaml_path,
                          const MapServerSave &options = {});

    /// \brief An 8-bit image layer of a map_server map, flipped to (x, y) with y up.
    struct RawImageLayer
    {
        MapServerMetadata metadata;  ///< the YAML's contents
        GridGeometry geometry;       ///< size = the image's; resolution and origin from the YAML
        /// Element (x, y): the pixel value of cell (x, y); for colour images round(mean of R, G, B).
        Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> values;
    };

    /// \brief Reads the raw 8-bit pixel values of a map_server map's image (e.g. ground-truth maps that
    /// store 255 / 0 / 128 in mode raw); mode, negate and thresholds are validated but not applied.
    /// \throws InputError for a bad YAML, a missing, unreadable or corrupt image, or a 16-bit image.
    RawImageLayer loadRawImageLayer(const std::string &yaml_path);
}  // namespace trav::io
