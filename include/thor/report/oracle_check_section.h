// The oracle check in a figure's report: the Markdown section made from the oracle_check.json that
// exp/sweep_oracle_check.h wrote (the oracle's error where each configuration's learner went, Theorem 2's
// bound with it, and which runs the rows checked).
#ifndef THOR_REPORT_ORACLE_CHECK_SECTION_H_
#define THOR_REPORT_ORACLE_CHECK_SECTION_H_

#include <string>

namespace thor::report {

// The report's Markdown section from <sweep_dir>/oracle_check.json ("" when there is none).
std::string OracleCheckSection(const std::string& sweep_dir);

}  // namespace thor::report

#endif  // THOR_REPORT_ORACLE_CHECK_SECTION_H_
