// The explicit list of tasks seer knows, by name (`seer env list`).
//
// Adding a task: write the env under envs/<family>/ and add one line to the list in
// registry.cc. No static registration: the list is the registry.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "seer/core/env.h"

namespace seer {

struct TaskInfo {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Env>()> make;
};

// Every registered task, in the order `seer env list` shows them.
const std::vector<TaskInfo>& Tasks();
std::vector<std::string> TaskNames();

// Makes task `name`; throws seer::Error listing the tasks and the nearest name when unknown.
std::unique_ptr<Env> MakeEnv(std::string_view name);

}  // namespace seer
