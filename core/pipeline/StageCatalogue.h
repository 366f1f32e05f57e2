#pragma once
// Every recipe stage and its parameters, read from the stages' own visit() declarations: the id, the
// version, and per parameter its name, default, range and help. `osteomesh-cli stages` prints it, the
// man page's STAGES section is checked against it, and `--set STAGE.FIELD=VALUE` errors point to it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Params.h"

namespace osteo::pipeline {

struct ParamInfo {
  std::string name;
  nlohmann::json value;  // the default
  Range range;
  std::string help;
};

struct StageInfo {
  std::string id;
  int version = 1;
  std::vector<ParamInfo> params;
};

const std::vector<StageInfo>& stageCatalogue();  // in the order of pipeline::Stage
std::string catalogueText();                     // "aniso (v1)\n  aniso.iterations = 5  [0, 100]  help\n..."

}  // namespace osteo::pipeline
