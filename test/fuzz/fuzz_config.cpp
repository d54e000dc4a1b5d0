// libFuzzer target: the YAML config loaders, CemrlConfig::fromText (every section, the
// env one through EnvConfig::fromYaml and TriggerConfig::fromYaml) and EnvConfig::fromYaml
// on its own, as the sim node reads `~env`. Unknown keys and bad values must throw
// std::invalid_argument; YAML syntax errors are YAML::Exception (a std::runtime_error).
// Input: the YAML text. Seeds: config/*.yaml and the test configs; dictionary: config.dict.
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "cemrl/env/env_config.h"
#include "cemrl/config/cemrl_config.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cemrl::CemrlConfig c = cemrl::CemrlConfig::fromText(text);
    // What was accepted is consistent, and its stored text (what checkpoints keep and
    // CemrlModel::read parses again) is accepted too: otherwise a run could write
    // checkpoints that no node loads.
    c.env.validate();
    FUZZ_CHECK(c.encoder.num_classes >= 1 && c.encoder.latent_dim >= 1);
    FUZZ_CHECK(c.encoder.input_dim == 2 * c.sac.obs_dim + c.sac.action_dim + 1);
    bool reread = false;
    try {
      (void)cemrl::CemrlConfig::fromText(c.yaml);
      reread = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stored config text refused: %s\n", e.what());
    }
    FUZZ_CHECK(reread);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {  // YAML::Exception, MuJoCo model load errors
  }
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap() && root["env"]) (void)cemrl::EnvConfig::fromYaml(root["env"]);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
