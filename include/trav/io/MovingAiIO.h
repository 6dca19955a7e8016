#pragma once
/// \file
/// \brief MovingAI grid benchmark maps (`.map`) and scenario files (`.scen`), Sturtevant 2012
/// (https://movingai.com/benchmarks/formats.html).
///
/// A `.map` file: the header lines `type octile`, `height H`, `width W` (type first; height and width in
/// either order), the line `map`, then H rows of W characters. Row 0 of the file is the TOP row of the
/// map: file row r is cell row y = H - 1 - r, file column c is cell x = c.
///
/// Terrain characters and what they become:
/// | character | meaning | traversability |
/// | --- | --- | --- |
/// | `.` `G` | passable ground | observed, p = 1 |
/// | `@` `O` | out of bounds | observed, lethal, p = 0 |
/// | `T` | trees (impassable) | observed, lethal, p = 0 |
/// | `S` | swamp (passable, slowly) | observed, p = MovingAiOptions::swamp_probability |
/// | `W` | water (impassable for ground robots) | observed, lethal, p = 0 |

#include "trav/core/GridGeometry.h"
#include "trav/core/TraversabilityMap.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace trav::io
{
    /// \brief Options of loadMovingAiMap().
    struct MovingAiOptions
    {
        /// Traversability probability of swamp cells (`S`), in [0, 1].
        float swamp_probability = 0.3F;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief Reads a MovingAI `.map` file as a fully observed traversability map.
    /// \param resolution edge length of a cell [m], finite and > 0
    /// \param origin world position of the lower-left corner of the map [m]
    /// \throws InputError naming the file, line and (for terrain) column and character: a malformed or
    /// missing header line, a non-positive or non-numeric size, a row of the wrong width, fewer or more
    /// rows than the height, an unknown character; or invalid options / geometry.
    TraversabilityMap loadMovingAiMap(const std::string &path, double resolution = 1.0,
                                      const Eigen::Vector2d &origin = Eigen::Vector2d::Zero(),
                                      const MovingAiOptions &options = {});

    /// \brief One line of a MovingAI `.scen` file. Positions are MovingAI's: column x from the left, row
    /// y from the TOP of the map; startCell() / goalCell() convert them to trav cells (y up).
    struct MovingAiScenario
    {
        int bucket = 0;               ///< difficulty bucket
        std::string map;              ///< the map's file name as written in the scenario
        int map_width = 0;            ///< the map's width [cells]
        int map_height = 0;           ///< the map's height [cells]
        int start_column = 0;         ///< start x (column from the left)
        int start_row = 0;            ///< start y (row from the top)
        int goal_column = 0;          ///< goal x (column from the left)
        int goal_row = 0;             ///< goal y (row from the top)
        double optimal_length = 0.0;  ///< optimal octile path length [cells]; times resolution gives [m]

        /// \brief The start as a trav cell: {start_column, map_height - 1 - start_row}.
        CellIndex startCell() const
        {
            return {start_column, map_height - 1 - start_row};
        }
        /// \brief The goal as a trav cell: {goal_column, map_height - 1 - goal_row}.
        CellIndex goalCell() const
        {
            return {goal_column, map_height - 1 - goal_row};
        }
    };

    /// \brief Reads a MovingAI `.scen` file: an optional `version <v>` line, then one scenario per line of
    /// nine fields separated by tabs or spaces (bucket, map, map width, map height, start x, start y,
    /// goal x, goal y, optimal length). Blank lines are skipped.
    /// \throws InputError naming the file, line and field: an empty file, a line with the wrong number of
    /// fields, a field that is not a number, a start or goal outside the map.
    std::vector<MovingAiScenario> loadMovingAiScenarios(const std::string &path);
}  // namespace trav::io
