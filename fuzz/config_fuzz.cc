// Fuzz target: the YAML config and `key=value` overrides (core/config, train/run_config).
// Input: YAML text, then optionally a line "%%" and one override per line. The YAML goes
// through the binder of a whole run's config, and as a resolved config.yaml read back on
// resume; the overrides go through ComposeRunConfig over the real presets.
#include <string>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "seer/core/config.h"
#include "seer/train/run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace seer;
  const auto parts = fuzz::SplitParts(fuzz::AsText(data, size));
  const std::string_view yaml = parts.first, rest = parts.second;
  std::vector<std::string> overrides;
  for (size_t at = 0; at < rest.size();) {
    size_t end = rest.find('\n', at);
    if (end == std::string_view::npos) end = rest.size();
    if (end > at) overrides.emplace_back(rest.substr(at, end - at));
    at = end + 1;
  }

  // The preset layer: every leaf of the text, checked against every key.
  fuzz::Clean([&] {
    RunConfig c;
    ConfigBinder b;
    Bind(b, c);
    b.ApplyYamlText(std::string(yaml), "fuzz.yaml");
    for (const auto& o : overrides) b.ApplyOverride(o);
    (void)b.ToYaml();
    (void)b.Describe();
  });
  // A resolved config.yaml (what --resume reads).
  fuzz::Clean([&] {
    fuzz::TempFile f({data, yaml.size()}, ".yaml");
    (void)LoadResolvedConfig(f.path());
  });
  // The command line over the shipped presets (the task and method choose the files read).
  fuzz::Clean([&] {
    std::string resolved, described;
    (void)ComposeRunConfig(SEER_FUZZ_CONFIG_DIR, overrides, &resolved, &described);
  });
  return 0;
}
