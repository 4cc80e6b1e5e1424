// The oracle at each discount the learners use, from one expert and one demonstrations file
// (docs/method.md §9): the oracle is a potential of the learners' shaped reward, so it is fitted with
// the learners' own discount, and a figure whose runs use more than one discount (a grid over gamma)
// needs one oracle per discount, all from the same demonstrations so that they differ by the discount
// alone. An experiment's `oracle.discounts` lists them; each is fitted into its own file named by the
// discount (oracle_gamma<discount>.json, with its stamp), and a THOR run takes the file whose discount
// is its own. Without the list the pipeline fits one oracle, at the runs' discount, into oracle.json,
// as it always has.
#ifndef THOR_EXP_ORACLE_DISCOUNTS_H_
#define THOR_EXP_ORACLE_DISCOUNTS_H_

#include <string>
#include <vector>

namespace thor::exp {

// One oracle of an oracle directory: its discount and file.
struct DiscountOracle {
  double discount = 0;
  std::string file;
};

// The discount as it appears in a file name: the shortest text that reads back as the same double
// ("0.999", "0.995", "1").
std::string DiscountTag(double discount);

// <dir>/oracle_gamma<DiscountTag(discount)>.json, and its stamp <dir>/oracle_gamma<...>.stamp.json.
std::string DiscountOracleFile(const std::string& dir, double discount);
std::string DiscountOracleStamp(const std::string& dir, double discount);

// The oracle of `oracles` fitted at `discount`, exactly; throws thor::Error naming `who`, the discount
// and the discounts there are when none is.
const DiscountOracle& OracleForDiscount(const std::vector<DiscountOracle>& oracles, double discount,
                                        const std::string& who);

// The oracle file in `oracle_dir` (a `thor reproduce` output's oracle/) that the runs planned in
// `sweep_dir` were shaped with: the file their plan names, looked up by its name in `oracle_dir` (so
// that a results directory moved elsewhere still finds it); oracle.json when no plan names one.
std::string OracleFileOfSweep(const std::string& oracle_dir, const std::string& sweep_dir);

// False, with a message, when `discounts` holds a value outside (0, 1] or one twice.
bool ValidateDiscounts(const std::vector<double>& discounts, std::string* error);

}  // namespace thor::exp

#endif  // THOR_EXP_ORACLE_DISCOUNTS_H_
