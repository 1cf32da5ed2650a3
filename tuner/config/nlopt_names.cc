// The NLopt algorithm names tuner.nlopt.algorithm and tuner.nlopt.local_algorithm accept, so
// that the config can be validated without linking NLopt. NLopt's own enum order (NLopt 2.7:
// nlopt_algorithm_to_string(k) for k < NLOPT_NUM_ALGORITHMS); a tune test compares this table
// with the linked NLopt, name for name.
#include <string>
#include <vector>

#include "ringtune/config/config.h"

namespace ringtune {

const std::vector<std::string>& NloptAlgorithmNames() {
  static const std::vector<std::string> names = {
      "GN_DIRECT",
      "GN_DIRECT_L",
      "GN_DIRECT_L_RAND",
      "GN_DIRECT_NOSCAL",
      "GN_DIRECT_L_NOSCAL",
      "GN_DIRECT_L_RAND_NOSCAL",
      "GN_ORIG_DIRECT",
      "GN_ORIG_DIRECT_L",
      "GD_STOGO",
      "GD_STOGO_RAND",
      "LD_LBFGS_NOCEDAL",
      "LD_LBFGS",
      "LN_PRAXIS",
      "LD_VAR1",
      "LD_VAR2",
      "LD_TNEWTON",
      "LD_TNEWTON_RESTART",
      "LD_TNEWTON_PRECOND",
      "LD_TNEWTON_PRECOND_RESTART",
      "GN_CRS2_LM",
      "GN_MLSL",
      "GD_MLSL",
      "GN_MLSL_LDS",
      "GD_MLSL_LDS",
      "LD_MMA",
      "LN_COBYLA",
      "LN_NEWUOA",
      "LN_NEWUOA_BOUND",
      "LN_NELDERMEAD",
      "LN_SBPLX",
      "LN_AUGLAG",
      "LD_AUGLAG",
      "LN_AUGLAG_EQ",
      "LD_AUGLAG_EQ",
      "LN_BOBYQA",
      "GN_ISRES",
      "AUGLAG",
      "AUGLAG_EQ",
      "G_MLSL",
      "G_MLSL_LDS",
      "LD_SLSQP",
      "LD_CCSAQ",
      "GN_ESCH",
      "GN_AGS",
  };
  return names;
}

}  // namespace ringtune
