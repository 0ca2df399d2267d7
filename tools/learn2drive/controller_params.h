// `--controller-param` items (run's repeatable option, a sweep grid's controller-param lines):
// NAME=VALUE for the run's controller, or CONTROLLER.NAME=VALUE for that controller only, so that
// one sweep grid over controllers gives each its own parameters.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace l2d::cli {

/// The parameters `items` give `controller` (the one the run takes: --controller, or the
/// scenario's default; without --controller a scoped item was dropped, a review of the change):
/// NAME -> value. A scoped item of another registered controller is checked (its name must be a
/// parameter of that controller: a misspelt one went unnoticed in every point) and left out.
/// Throws InputError "--controller-param: ..." for an item that is not NAME=VALUE with a finite
/// value, an unknown scope or parameter, or a parameter given twice.
std::map<std::string, double> parse_controller_params(const std::vector<std::string>& items, const std::string& controller);

/// Whether `item` reaches a run of `controller`: false only for a valid scoped item
/// CONTROLLER.NAME=VALUE of another controller (parse_controller_params leaves it out), true for
/// every other item, including one parse_controller_params refuses (the run fails on it).
bool controller_param_applies(const std::string& item, const std::string& controller);

}  // namespace l2d::cli
