// Typed configuration: plain structs bound to dotted keys, filled from YAML presets and
// `key=value` overrides (Hydra's convention).
//
// Each config struct keeps its fields with defaults and a comment; a Bind function registers
// every field with a ConfigBinder under a dotted key ("train.steps"), with its type, its range
// or choices, and a one-line help. The binder then
//   - parses YAML presets (nested maps flatten to dotted keys) and key=value overrides,
//   - checks types and ranges, and rejects unknown keys listing the valid ones and the nearest,
//   - records where each value came from, and writes the resolved config as YAML.
// Errors name the key and the source (file:line or "command line").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace seer {

class ConfigBinder {
 public:
  enum class Type { kInt, kDouble, kBool, kString };

  struct Field {
    std::string key;
    Type type;
    std::variant<int64_t*, int*, double*, bool*, std::string*> ptr;
    std::string help;
    std::optional<double> lo, hi;      // inclusive range for numbers
    std::vector<std::string> choices;  // allowed values for strings (empty: any)
    std::string source = "default";    // where the current value came from
  };

  // Registration. The returned reference lets the caller add a range or choices.
  ConfigBinder& Add(const std::string& key, int64_t* p, const std::string& help);
  ConfigBinder& Add(const std::string& key, int* p, const std::string& help);
  ConfigBinder& Add(const std::string& key, double* p, const std::string& help);
  ConfigBinder& Add(const std::string& key, bool* p, const std::string& help);
  ConfigBinder& Add(const std::string& key, std::string* p, const std::string& help);
  // Constraints on the field added last.
  ConfigBinder& Range(double lo, double hi);
  ConfigBinder& Min(double lo);
  ConfigBinder& Choices(std::vector<std::string> choices);

  // Sets `key` from its text form; `source` names where it came from for error messages.
  void Set(const std::string& key, const std::string& value, const std::string& source);
  // Applies one `key=value` command-line argument.
  void ApplyOverride(const std::string& arg);
  // Applies every leaf of a YAML file (nested maps are dotted keys).
  void ApplyYamlFile(const std::string& path);
  void ApplyYamlText(const std::string& text, const std::string& source_name);

  bool Has(const std::string& key) const { return Find(key) != nullptr; }
  std::vector<std::string> Keys() const;
  const std::vector<Field>& fields() const { return fields_; }
  // The current value of key in its text form.
  std::string ValueText(const std::string& key) const;

  // The resolved config as nested YAML, in registration order.
  std::string ToYaml() const;
  // One line per key: "key = value   # help [source]".
  std::string Describe() const;

 private:
  Field* Find(const std::string& key);
  const Field* Find(const std::string& key) const;
  ConfigBinder& AddField(Field f);
  [[noreturn]] void UnknownKey(const std::string& key, const std::string& source) const;

  std::vector<Field> fields_;
};

// Splits "key=value" (first '='); throws seer::Error naming the argument when malformed.
std::pair<std::string, std::string> SplitOverride(const std::string& arg);

}  // namespace seer
