#include "seer/core/config.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "seer/core/error.h"
#include "seer/core/strings.h"

namespace seer {

namespace {

std::string FormatDouble(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  // Keep a decimal point so that YAML readers see a float.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string Where(const std::string& key, const std::string& source) {
  return "config key '" + key + "' (" + source + ")";
}

const char* TypeName(ConfigBinder::Type t) {
  switch (t) {
    case ConfigBinder::Type::kInt: return "an integer";
    case ConfigBinder::Type::kDouble: return "a number";
    case ConfigBinder::Type::kBool: return "true or false";
    case ConfigBinder::Type::kString: return "a string";
  }
  return "";
}

std::optional<double> ParseDouble(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<int64_t> ParseInt(const std::string& s) {
  if (s.empty()) return std::nullopt;
  int64_t v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc() && r.ptr == s.data() + s.size()) return v;
  // Accept exact integers written in float notation, e.g. steps=1e6.
  auto d = ParseDouble(s);
  if (d && std::isfinite(*d) && std::floor(*d) == *d && std::fabs(*d) < 9.0e15) {
    return static_cast<int64_t>(*d);
  }
  return std::nullopt;
}

std::optional<bool> ParseBool(const std::string& s) {
  if (s == "true" || s == "True" || s == "yes" || s == "1" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "0" || s == "off") return false;
  return std::nullopt;
}

template <typename T>
ConfigBinder::Field MakeField(const std::string& key, ConfigBinder::Type type, T* p,
                              const std::string& help) {
  ConfigBinder::Field f;
  f.key = key;
  f.type = type;
  f.ptr = p;
  f.help = help;
  return f;
}

}  // namespace

ConfigBinder& ConfigBinder::AddField(Field f) {
  SEER_CHECK(Find(f.key) == nullptr) << "config key '" << f.key << "' registered twice";
  fields_.push_back(std::move(f));
  return *this;
}

ConfigBinder& ConfigBinder::Add(const std::string& key, int64_t* p, const std::string& help) {
  return AddField(MakeField(key, Type::kInt, p, help));
}
ConfigBinder& ConfigBinder::Add(const std::string& key, int* p, const std::string& help) {
  return AddField(MakeField(key, Type::kInt, p, help));
}
ConfigBinder& ConfigBinder::Add(const std::string& key, double* p, const std::string& help) {
  return AddField(MakeField(key, Type::kDouble, p, help));
}
ConfigBinder& ConfigBinder::Add(const std::string& key, bool* p, const std::string& help) {
  return AddField(MakeField(key, Type::kBool, p, help));
}
ConfigBinder& ConfigBinder::Add(const std::string& key, std::string* p, const std::string& help) {
  return AddField(MakeField(key, Type::kString, p, help));
}

ConfigBinder& ConfigBinder::Range(double lo, double hi) {
  fields_.back().lo = lo;
  fields_.back().hi = hi;
  return *this;
}
ConfigBinder& ConfigBinder::Min(double lo) {
  fields_.back().lo = lo;
  return *this;
}
ConfigBinder& ConfigBinder::Choices(std::vector<std::string> choices) {
  fields_.back().choices = std::move(choices);
  return *this;
}

ConfigBinder::Field* ConfigBinder::Find(const std::string& key) {
  for (auto& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}
const ConfigBinder::Field* ConfigBinder::Find(const std::string& key) const {
  return const_cast<ConfigBinder*>(this)->Find(key);
}

std::vector<std::string> ConfigBinder::Keys() const {
  std::vector<std::string> k;
  for (const auto& f : fields_) k.push_back(f.key);
  return k;
}

void ConfigBinder::UnknownKey(const std::string& key, const std::string& source) const {
  const auto keys = Keys();
  throw Error("unknown config key '" + key + "' (" + source + "); did you mean '" +
              NearestMatch(key, keys) + "'? valid keys: " + Join(keys));
}

void ConfigBinder::Set(const std::string& key, const std::string& value,
                       const std::string& source) {
  Field* f = Find(key);
  if (!f) UnknownKey(key, source);
  const auto bad_type = [&] {
    throw Error(Where(key, source) + ": expected " + TypeName(f->type) + ", got '" + value + "'");
  };
  const auto check_range = [&](double v, const std::string& text) {
    if ((f->lo && v < *f->lo) || (f->hi && v > *f->hi)) {
      std::string range = f->hi ? "[" + FormatDouble(f->lo.value_or(-INFINITY)) + ", " +
                                      FormatDouble(*f->hi) + "]"
                                : ">= " + FormatDouble(*f->lo);
      if (f->type == Type::kInt) {
        range = f->hi ? "[" + std::to_string(static_cast<int64_t>(*f->lo)) + ", " +
                            std::to_string(static_cast<int64_t>(*f->hi)) + "]"
                      : ">= " + std::to_string(static_cast<int64_t>(*f->lo));
      }
      throw Error(Where(key, source) + ": " + text + " is out of range " + range);
    }
  };
  switch (f->type) {
    case Type::kInt: {
      auto v = ParseInt(value);
      if (!v) bad_type();
      check_range(static_cast<double>(*v), std::to_string(*v));
      if (auto* p = std::get_if<int64_t*>(&f->ptr)) {
        **p = *v;
      } else {
        if (*v > INT32_MAX || *v < INT32_MIN) check_range(INFINITY, std::to_string(*v));
        *std::get<int*>(f->ptr) = static_cast<int>(*v);
      }
      break;
    }
    case Type::kDouble: {
      auto v = ParseDouble(value);
      if (!v || !std::isfinite(*v)) bad_type();
      check_range(*v, value);
      *std::get<double*>(f->ptr) = *v;
      break;
    }
    case Type::kBool: {
      auto v = ParseBool(value);
      if (!v) bad_type();
      *std::get<bool*>(f->ptr) = *v;
      break;
    }
    case Type::kString: {
      if (!f->choices.empty()) {
        bool ok = false;
        for (const auto& c : f->choices) ok |= c == value;
        if (!ok) {
          throw Error(Where(key, source) + ": '" + value + "' is not one of: " +
                      Join(f->choices) + " (did you mean '" + NearestMatch(value, f->choices) +
                      "'?)");
        }
      }
      *std::get<std::string*>(f->ptr) = value;
      break;
    }
  }
  f->source = source;
}

std::pair<std::string, std::string> SplitOverride(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("argument '" + arg + "' is not of the form key=value");
  }
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

void ConfigBinder::ApplyOverride(const std::string& arg) {
  auto [k, v] = SplitOverride(arg);
  Set(k, v, "command line");
}

void ConfigBinder::ApplyYamlText(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source_name + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw Error(source_name + ": the top level must be a map of keys");
  std::function<void(const YAML::Node&, const std::string&)> walk =
      [&](const YAML::Node& node, const std::string& prefix) {
        for (const auto& kv : node) {
          const std::string key = prefix + kv.first.as<std::string>();
          const std::string where =
              source_name + ":" + std::to_string(kv.first.Mark().line + 1);
          if (kv.second.IsMap()) {
            walk(kv.second, key + ".");
          } else if (kv.second.IsScalar()) {
            Set(key, kv.second.Scalar(), where);
          } else if (kv.second.IsNull()) {
            throw Error(Where(key, where) + ": has no value");
          } else {
            throw Error(Where(key, where) + ": lists are not supported here");
          }
        }
      };
  walk(root, "");
}

void ConfigBinder::ApplyYamlFile(const std::string& path) {
  std::ostringstream text;
  {
    std::ifstream in(path);
    if (!in) throw Error("cannot open config file '" + path + "'");
    text << in.rdbuf();
  }
  ApplyYamlText(text.str(), path);
}

std::string ConfigBinder::ValueText(const std::string& key) const {
  const Field* f = Find(key);
  SEER_CHECK(f != nullptr) << "no config key '" << key << "'";
  return std::visit(
      [&](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          return FormatDouble(*p);
        } else if constexpr (std::is_same_v<T, bool>) {
          return *p ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return *p;
        } else {
          return std::to_string(*p);
        }
      },
      f->ptr);
}

std::string ConfigBinder::ToYaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  std::vector<std::string> open;  // current nesting of map keys
  for (const auto& f : fields_) {
    std::vector<std::string> parts;
    std::stringstream ss(f.key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    // Close maps that this key is not inside, open the ones it needs.
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    while (open.size() > common) {
      out << YAML::EndMap;
      open.pop_back();
    }
    for (size_t i = common; i + 1 < parts.size(); ++i) {
      out << YAML::Key << parts[i] << YAML::Value << YAML::BeginMap;
      open.push_back(parts[i]);
    }
    out << YAML::Key << parts.back() << YAML::Value;
    const std::string v = ValueText(f.key);
    if (f.type == Type::kString) {
      out << YAML::DoubleQuoted << v;
    } else {
      out << v;
    }
  }
  while (!open.empty()) {
    out << YAML::EndMap;
    open.pop_back();
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string ConfigBinder::Describe() const {
  std::ostringstream o;
  for (const auto& f : fields_) {
    o << "  " << f.key << " = " << ValueText(f.key) << "   # " << f.help;
    if (f.source != "default") o << " [" << f.source << "]";
    o << "\n";
  }
  return o.str();
}

}  // namespace seer
