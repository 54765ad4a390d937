// The all-examples predictor fit (docs/method.md §10): every training example trains both predictor
// sets. Example i's target row is modelled as the blend of the min and max predictions with its
// weight w_i, y_i = A x_i + w_i B x_i, solved by ridge least squares with P_min = A, P_max = A + B.
// The design [x_i, w_i x_i] depends only on the features and the weights, so one solve operator
// serves every triangle: per triangle the fit is one small matrix product.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

struct PredictorPairOperator {
  int features = 0;
  MatX G;  // 2F × n: [A | B] coefficients (as columns) = G · Y
};

// X: n × F pose features (the last column the constant 1, unpenalised, as is B's); w: n weights.
// The ridge is relative, as fit_ridge's: λ = ridge · ‖X‖²_F / F on every non-constant coefficient
// of A and B. Throws tsk::Error for non-finite inputs or mismatched sizes.
PredictorPairOperator predictor_pair_operator(const MatX& X, const std::vector<double>& w, double ridge);

// Y: n × rows targets; writes rows × F blocks into pmin and pmax (row-major, stride F), as float32.
void apply_predictor_pair(const PredictorPairOperator& op, const MatX& Y, int row0, float* pmin, float* pmax);

}  // namespace tsk
