// Writers of a diagnosis (diagnosis.hpp), apart from its computation, in the
// manner of Ceres' Solver::Summary: the `boomtab.diagnosis/2` JSON report
// (README, format notes), a brief text report (the verdict, how far, what
// next) and a full one (every section).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "diagnose/diagnosis.hpp"

namespace boomtab::diag {

constexpr const char* kDiagnosisFormat = "boomtab.diagnosis/2";

nlohmann::json to_json(const Spacecraft& sc, const Diagnosis& d);
std::string brief_report(const Diagnosis& d);
std::string full_report(const Spacecraft& sc, const Diagnosis& d);

}  // namespace boomtab::diag
