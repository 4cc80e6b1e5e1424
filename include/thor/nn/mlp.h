// A small fully connected network on Eigen, one sample per column of a batch Mat.
//
//   a_0 = x,  z_l = W_l a_{l-1} + b_l,  a_l = act(z_l) for hidden layers (tanh by default), output a_L = z_L.
//
// All parameters live in one flat Vec: for each layer l in order, W_l (out_l x in_l, column-major) then
// b_l; Eigen::Map views give per-layer access. Besides Forward and Backward (the vector-Jacobian product
// in parameter space, i.e. the gradient for a given output gradient), the network offers the
// Jacobian-vector product in parameter space (the output tangent for a parameter direction), which with
// Backward gives Fisher-vector products J^T M J v without forming J.
//
// Glorot-uniform init (Glorot & Bengio 2010): W ~ U(-s, s), s = sqrt(6 / (in + out)), zero biases, the
// output layer's weights scaled by `output_scale` (0.1 in the TRPO-GAE code base, docs/method.md §7).
#ifndef THOR_NN_MLP_H_
#define THOR_NN_MLP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "thor/core/enum_names.h"
#include "thor/core/rng.h"
#include "thor/core/types.h"

namespace thor::nn {

enum class Activation { kTanh, kRelu };

// Arithmetic of the forward and backward passes. Parameters, inputs and outputs are double either
// way; kFloat32 converts them at the boundary and computes in float (twice the vector lanes), the
// precision of the PyTorch baselines.
enum class Precision { kFloat64, kFloat32 };

namespace internal {
// The buffers of one precision: activations a_1..a_L (a_L is the output), each out_l x (at least n:
// they only grow, as batches differ in size from one iteration to the next and a reallocation each
// time would cost fresh pages from the kernel), scratch for Backward/Jvp, and for float32 the
// converted operands (the parameters' float copy is the network's own: Mlp::params32_).
template <typename T>
struct MlpBuffers {
  using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  std::vector<MatT> act, grad, tangent, weights_t;
  MatT x, grad_out, out_tangent, grad_x;
  VecT direction, grad_params;
};
}  // namespace internal

// What a Forward's input is: a new batch, or the very input (shape and values) of the last Forward with
// the same workspace. A fit that evaluates many parameter vectors on one batch says so, and the float32
// passes then reuse their converted copy of it instead of converting it again.
enum class Input { kNew, kAsLastForward };

// Activations of one batch, kept for Backward and Jvp. Owned by the caller and reused across calls.
struct MlpWorkspace {
  Index cols = 0;                              // columns of the last Forward
  Precision precision = Precision::kFloat64;   // arithmetic of the last Forward
  internal::MlpBuffers<double> f64;
  internal::MlpBuffers<float> f32;
  Mat output32;  // the output of the last float32 Forward, as double
  // The network output of the last Forward (out_dim x cols).
  Eigen::Block<const Mat, Eigen::Dynamic, Eigen::Dynamic, true> output() const {
    return (precision == Precision::kFloat64 ? f64.act.back() : output32).leftCols(cols);
  }
};

// The number of parameters of an Mlp with layer sizes `sizes` (input, hidden..., output; each >= 1),
// or -1 when it exceeds `limit`: a loader checks the sizes a file states against the parameters the
// file holds before anything is allocated.
int64_t MlpParamCount(const std::vector<int>& sizes, int64_t limit);

class Mlp {
 public:
  Mlp() = default;
  // Layer sizes: in_dim, hidden..., out_dim.
  Mlp(int in_dim, const std::vector<int>& hidden, int out_dim, Activation activation = Activation::kTanh);

  int in_dim() const { return sizes_.front(); }
  int out_dim() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  const std::vector<int>& sizes() const { return sizes_; }
  std::vector<int> hidden() const { return {sizes_.begin() + 1, sizes_.end() - 1}; }
  Activation activation() const { return activation_; }
  Precision precision() const { return precision_; }
  void set_precision(Precision precision);
  Index num_params() const { return params_.size(); }

  // The flat parameter vector (layout in the file comment).
  const Vec& params() const { return params_; }
  void set_params(const Eigen::Ref<const Vec>& params);
  // Offsets of W_l and b_l in params().
  Index weight_offset(int layer) const { return offsets_[layer]; }
  Index bias_offset(int layer) const { return offsets_[layer] + Index(sizes_[layer + 1]) * sizes_[layer]; }
  // Views of W_l (out_l x in_l) and b_l into params().
  Eigen::Map<const Mat> W(int layer) const;
  Eigen::Map<const Vec> b(int layer) const;

  // Glorot-uniform weights, zero biases, output weights times `output_scale`.
  void InitGlorot(Rng& rng, double output_scale = 0.1);

  // Forward pass on x (in_dim x n); the output is ws->output() (out_dim x n).
  void Forward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, Input input = Input::kNew) const;
  // Output only, for one-off evaluations (allocates).
  Mat Predict(const Eigen::Ref<const Mat>& x) const;

  // Vector-Jacobian product: with ws from Forward(x), adds nothing and writes
  //   grad_params = sum_j (d out_j / d params)^T grad_out.col(j)
  // (the gradient of sum_j <grad_out_j, out_j>). If grad_x is non-null, also writes d/dx (in_dim x n).
  void Backward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Mat>& grad_out,
                Eigen::Ref<Vec> grad_params, Mat* grad_x = nullptr) const;

  // Jacobian-vector product in parameter space: with ws from Forward(x), writes
  //   out_tangent.col(j) = (d out_j / d params) v                     (out_dim x n).
  void Jvp(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Vec>& v,
           Eigen::Ref<Mat> out_tangent) const;

  // Architecture and parameters as JSON ({"sizes": [...], "activation": ..., "precision": ...,
  // "params": [...]}; a missing precision reads as float64), with doubles written to round-trip exactly.
  std::string ToJsonString() const;
  static Mlp FromJsonString(const std::string& text, const std::string& where);

 private:
  std::vector<int> sizes_;
  std::vector<Index> offsets_;
  Activation activation_ = Activation::kTanh;
  Precision precision_ = Precision::kFloat64;
  Vec params_;
  // params_ in float while the precision is float32, converted whenever they change rather than at
  // every pass: a rollout's one-sample passes would otherwise convert every parameter for each step.
  Eigen::VectorXf params32_;
  void ConvertParams();
};

}  // namespace thor::nn

namespace thor {
template <>
struct EnumTable<nn::Activation> {
  static constexpr const char* kWhat = "activation";
  static constexpr std::array<std::pair<nn::Activation, const char*>, 2> kNames{
      {{nn::Activation::kTanh, "tanh"}, {nn::Activation::kRelu, "relu"}}};
};
template <>
struct EnumTable<nn::Precision> {
  static constexpr const char* kWhat = "precision";
  static constexpr std::array<std::pair<nn::Precision, const char*>, 2> kNames{
      {{nn::Precision::kFloat64, "float64"}, {nn::Precision::kFloat32, "float32"}}};
};
}  // namespace thor

#endif  // THOR_NN_MLP_H_
