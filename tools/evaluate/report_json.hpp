// The evaluation report as JSON for scripts: every figure, stable keys (docs/evaluation.md).
// Undefined figures (NaN: no sample, no denominator) are written as null. Tool code.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "algorithms/core/error.hpp"
#include "tools/evaluate/evaluation.hpp"

namespace pickline {

nlohmann::json reportToJson(const EvaluationReport& report);
// Writes reportToJson(report) indented, with a final newline.
Status writeReportJson(const std::string& path, const EvaluationReport& report);

}  // namespace pickline
