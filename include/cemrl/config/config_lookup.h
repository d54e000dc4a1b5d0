#pragma once

#include <string>
#include <vector>

namespace cemrl {

// The configs the package ships (config/*.yaml, README's Environments table) can be given
// by name, as the launch files' `env` arg does: `cemrl_train --config hopper_stationary_vel`.
// A path to an existing file is returned as it is; a name without '/' and without an
// extension is config/NAME.yaml under packageDir(). Anything else throws
// std::invalid_argument that lists the shipped names.
std::string configPath(const std::string& name_or_path);

// Stems of config/*.yaml under packageDir(), sorted.
std::vector<std::string> shippedConfigNames();

}  // namespace cemrl
