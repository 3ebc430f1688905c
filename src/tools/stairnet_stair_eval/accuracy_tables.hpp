#pragma once

// stairnet_stair_eval's accuracy tables: printed by distance bin, checked against the targets,
// written as JSON.

#include <ostream>
#include <string>
#include <vector>

#include "eval_statistics.hpp"

namespace stairnet {
namespace eval {

// The rows of `frames` (by distance bin, 0.5-3.0 m, all) into `rows`, printed under `title`.
void printRows(const std::string& title, const std::vector<FrameResult>& frames,
               std::vector<Row>& rows);

// The 3D stair model's targets on the 0.5-3 m row (stricter for ground-truth masks than for
// the network's); prints the verdict.
bool checkTargets(const Row& row, bool network);

// `"name": [rows]` and a comma unless `last`.
void writeJson(std::ostream& out, const std::string& name, const std::vector<Row>& rows, bool last);

}  // namespace eval
}  // namespace stairnet
