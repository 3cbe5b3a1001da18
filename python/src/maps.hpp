#pragma once
// A map set held by Python, with what the reader resolved about it (the
// layout, where the centre, PA, distance and Vsys came from).
#include <memory>
#include <optional>
#include <string>

#include "twcore/survey_maps.hpp"

namespace twmock_python {

struct Maps {
  std::shared_ptr<twcore::MapSet> maps = std::make_shared<twcore::MapSet>();
  std::optional<twcore::SurveyMaps> survey;  // read_maps only (its .maps is moved into `maps`)
  std::string source;                        // the file, "observe", or "arrays"
};

}  // namespace twmock_python
