#include "dem/model.hpp"

namespace dem {

PairResultPrecision defaultPairResultPrecision() {
#if DEM_DEFAULT_PAIR_RESULTS_DOUBLE
  return PairResultPrecision::Double;
#else
  return PairResultPrecision::Single;
#endif
}

const char* pairResultPrecisionName(PairResultPrecision p) {
  return p == PairResultPrecision::Double ? "double" : "single";
}

}  // namespace dem
