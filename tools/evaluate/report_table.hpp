// The evaluation report as a table for people (stdout). Undefined figures print as "-".
#pragma once

#include <string>

#include "tools/evaluate/evaluation.hpp"

namespace pickline {

std::string formatReportTable(const EvaluationReport& report);

}  // namespace pickline
