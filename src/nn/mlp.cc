#include "thor/nn/mlp.h"

#include <algorithm>
#include <cmath>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"
#include "dense_kernels.h"

namespace thor::nn {

Activation ParseActivation(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  throw Error(Str("activation must be 'tanh' or 'relu', got '", name, "'"));
}

const char* ActivationName(Activation activation) {
  return activation == Activation::kTanh ? "tanh" : "relu";
}

Mlp::Mlp(int in_dim, const std::vector<int>& hidden, int out_dim, Activation activation)
    : activation_(activation) {
  THOR_CHECK_GT(in_dim, 0);
  THOR_CHECK_GT(out_dim, 0);
  sizes_.push_back(in_dim);
  for (int h : hidden) {
    THOR_CHECK_GT(h, 0);
    sizes_.push_back(h);
  }
  sizes_.push_back(out_dim);
  Index total = 0;
  for (int l = 0; l < num_layers(); ++l) {
    offsets_.push_back(total);
    total += Index(sizes_[l + 1]) * (sizes_[l] + 1);
  }
  params_ = Vec::Zero(total);
}

void Mlp::set_params(const Eigen::Ref<const Vec>& params) {
  THOR_CHECK_EQ(params.size(), params_.size());
  params_ = params;
}

Eigen::Map<const Mat> Mlp::W(int layer) const {
  return Eigen::Map<const Mat>(params_.data() + weight_offset(layer), sizes_[layer + 1], sizes_[layer]);
}

Eigen::Map<const Vec> Mlp::b(int layer) const {
  return Eigen::Map<const Vec>(params_.data() + bias_offset(layer), sizes_[layer + 1]);
}

void Mlp::InitGlorot(Rng& rng, double output_scale) {
  params_.setZero();
  for (int l = 0; l < num_layers(); ++l) {
    const double s = std::sqrt(6.0 / (sizes_[l] + sizes_[l + 1]));
    const double scale = (l == num_layers() - 1) ? output_scale : 1.0;
    // column-major order of W_l, so the draw order is fixed by the layout
    const Index count = Index(sizes_[l + 1]) * sizes_[l];
    for (Index i = 0; i < count; ++i) params_[weight_offset(l) + i] = scale * rng.Uniform(-s, s);
  }
}

void Mlp::Resize(MlpWorkspace* ws, Index n) const {
  const int L = num_layers();
  ws->act.resize(L);
  ws->grad.resize(L);
  ws->tangent.resize(L);
  ws->cols = n;
  for (int l = 0; l < L; ++l)
    if (ws->act[l].rows() != sizes_[l + 1] || ws->act[l].cols() < n) ws->act[l].resize(sizes_[l + 1], n + n / 4);
}

namespace {
// Columns per block: products run on blocks of the batch so that activations and Eigen's packing
// buffers stay in cache (and on the stack) whatever the batch size.
constexpr Index kBlock = 256;

void ApplyActivation(Activation activation, Eigen::Ref<Mat> z) {
  if (activation == Activation::kTanh) {
    for (Index j = 0; j < z.cols(); ++j) kernels::Tanh(z.col(j).data(), z.rows());
  } else {
    z.array() = z.array().max(0.0);
  }
}

// A read-only view of a block (both arms of a conditional as the same type, without copies).
template <class Block>
Eigen::Ref<const Mat> ConstBlock(const Block& block) {
  return Eigen::Ref<const Mat>(block);
}

// g *= act'(z), from the activation a = act(z).
void MultiplyDerivative(Activation activation, const Eigen::Ref<const Mat>& a, Eigen::Ref<Mat> g) {
  if (activation == Activation::kTanh)
    g.array() *= 1.0 - a.array().square();
  else
    g.array() *= (a.array() > 0.0).cast<double>();
}
}  // namespace

void Mlp::Forward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws) const {
  THOR_CHECK_EQ(x.rows(), in_dim());
  const Index n = x.cols();
  Resize(ws, n);
  const int L = num_layers();
  for (Index c = 0; c < n; c += kBlock) {
    const Index w = std::min(kBlock, n - c);
    for (int l = 0; l < L; ++l) {
      Eigen::Ref<Mat> z = ws->act[l].middleCols(c, w);
      const Eigen::Ref<const Mat> in = (l == 0) ? ConstBlock(x.middleCols(c, w)) : ConstBlock(ws->act[l - 1].middleCols(c, w));
      const bool hidden = l < L - 1;
      // z_l = W_l a_{l-1} + b_l, a_l = act(z_l)
      if (kernels::RowsSupported(z.rows())) {
        const bool fuse_tanh = hidden && activation_ == Activation::kTanh;
        kernels::Gemm(fuse_tanh ? kernels::Epilogue::kBiasTanh : kernels::Epilogue::kBias, W(l).data(), z.rows(),
                      in.rows(), in.data(), in.outerStride(), w, z.data(), z.outerStride(), b(l).data());
        if (hidden && !fuse_tanh) ApplyActivation(activation_, z);
      } else {
        z.noalias() = W(l) * in;
        z.colwise() += b(l);
        if (hidden) ApplyActivation(activation_, z);
      }
    }
  }
}

Mat Mlp::Predict(const Eigen::Ref<const Mat>& x) const {
  MlpWorkspace ws;
  Forward(x, &ws);
  return ws.output();
}

void Mlp::Backward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Mat>& grad_out,
                   Eigen::Ref<Vec> grad_params, Mat* grad_x) const {
  const int L = num_layers();
  const Index n = x.cols();
  THOR_CHECK_EQ(grad_out.rows(), out_dim());
  THOR_CHECK_EQ(grad_out.cols(), n);
  THOR_CHECK_EQ(ws->cols, n);
  THOR_CHECK_EQ(grad_params.size(), num_params());
  ws->grad.resize(L);
  for (int l = 0; l < L; ++l) ws->grad[l].resize(sizes_[l + 1], kBlock);
  if (grad_x != nullptr) grad_x->resize(in_dim(), n);
  // W_l^T, so that the kernels find the columns of g_{l-1} = W_l^T g_l contiguous
  ws->weights_t.resize(L);
  for (int l = 1; l < L; ++l)
    if (kernels::RowsSupported(sizes_[l])) ws->weights_t[l] = W(l).transpose();
  grad_params.setZero();
  for (Index c = 0; c < n; c += kBlock) {
    const Index w = std::min(kBlock, n - c);
    ws->grad[L - 1].leftCols(w) = grad_out.middleCols(c, w);
    for (int l = L - 1; l >= 0; --l) {
      Eigen::Ref<Mat> g = ws->grad[l].leftCols(w);
      const Eigen::Ref<const Mat> in = (l == 0) ? ConstBlock(x.middleCols(c, w)) : ConstBlock(ws->act[l - 1].middleCols(c, w));
      Eigen::Map<Mat> dW(grad_params.data() + weight_offset(l), sizes_[l + 1], sizes_[l]);
      Eigen::Map<Vec> db(grad_params.data() + bias_offset(l), sizes_[l + 1]);
      // dL/dW_l += g_l a_{l-1}^T, dL/db_l += sum_j g_l
      if (kernels::RowsSupported(g.rows()))
        kernels::AddOuterProducts(g.data(), g.rows(), g.outerStride(), in.data(), in.rows(), in.outerStride(), w,
                                  dW.data());
      else
        dW.noalias() += g * in.transpose();
      db += g.rowwise().sum();
      if (l == 0) {
        if (grad_x != nullptr) grad_x->middleCols(c, w).noalias() = W(0).transpose() * g;
        break;
      }
      // g_{l-1} = (W_l^T g_l) * act'(z_{l-1})
      Eigen::Ref<Mat> gp = ws->grad[l - 1].leftCols(w);
      const Eigen::Ref<const Mat> a = ws->act[l - 1].middleCols(c, w);
      if (kernels::RowsSupported(gp.rows()) && activation_ == Activation::kTanh) {
        THOR_CHECK_EQ(a.outerStride(), gp.outerStride());
        kernels::Gemm(kernels::Epilogue::kTanhGrad, ws->weights_t[l].data(), gp.rows(), g.rows(), g.data(),
                      g.outerStride(), w, gp.data(), gp.outerStride(), nullptr, a.data());
      } else {
        gp.noalias() = W(l).transpose() * g;
        MultiplyDerivative(activation_, a, gp);
      }
    }
  }
}

void Mlp::Jvp(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Vec>& v,
              Eigen::Ref<Mat> out_tangent) const {
  const int L = num_layers();
  const Index n = x.cols();
  THOR_CHECK_EQ(v.size(), num_params());
  THOR_CHECK_EQ(out_tangent.rows(), out_dim());
  THOR_CHECK_EQ(out_tangent.cols(), n);
  THOR_CHECK_EQ(ws->cols, n);
  ws->tangent.resize(L);
  for (int l = 0; l < L; ++l) ws->tangent[l].resize(sizes_[l + 1], kBlock);
  for (Index c = 0; c < n; c += kBlock) {
    const Index w = std::min(kBlock, n - c);
    for (int l = 0; l < L; ++l) {
      Eigen::Map<const Mat> dW(v.data() + weight_offset(l), sizes_[l + 1], sizes_[l]);
      Eigen::Map<const Vec> db(v.data() + bias_offset(l), sizes_[l + 1]);
      Eigen::Ref<Mat> t = ws->tangent[l].leftCols(w);
      // dz_l = dW_l a_{l-1} + W_l da_{l-1} + db_l, with da_{l-1} = act'(z_{l-1}) dz_{l-1}
      const Eigen::Ref<const Mat> in = (l == 0) ? ConstBlock(x.middleCols(c, w)) : ConstBlock(ws->act[l - 1].middleCols(c, w));
      if (l > 0) MultiplyDerivative(activation_, in, ws->tangent[l - 1].leftCols(w));
      if (kernels::RowsSupported(t.rows())) {
        kernels::Gemm(kernels::Epilogue::kBias, dW.data(), t.rows(), in.rows(), in.data(), in.outerStride(), w,
                      t.data(), t.outerStride(), db.data());
        if (l > 0) {
          const Eigen::Ref<const Mat> tp = ws->tangent[l - 1].leftCols(w);
          kernels::Gemm(kernels::Epilogue::kAdd, W(l).data(), t.rows(), tp.rows(), tp.data(), tp.outerStride(), w,
                        t.data(), t.outerStride());
        }
      } else {
        t.noalias() = dW * in;
        if (l > 0) t.noalias() += W(l) * ws->tangent[l - 1].leftCols(w);
        t.colwise() += db;
      }
    }
    out_tangent.middleCols(c, w) = ws->tangent[L - 1].leftCols(w);
  }
}

double Mlp::ForwardMacsPerSample() const {
  double macs = 0.0;
  for (int l = 0; l < num_layers(); ++l) macs += double(sizes_[l]) * sizes_[l + 1];
  return macs;
}

std::string Mlp::ToJsonString() const {
  Json j;
  j["sizes"] = sizes_;
  j["activation"] = ActivationName(activation_);
  j["params"] = std::vector<double>(params_.data(), params_.data() + params_.size());
  return j.dump();
}

Mlp Mlp::FromJsonString(const std::string& text, const std::string& where) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(Str(where, ": not valid JSON: ", e.what()));
  }
  RejectUnknownKeys(j, {"sizes", "activation", "params"}, where);
  std::vector<int> sizes;
  std::string activation = "tanh";
  std::vector<double> params;
  ReadKey(j, "sizes", &sizes, where);
  ReadKey(j, "activation", &activation, where);
  ReadKey(j, "params", &params, where);
  Require(sizes.size() >= 2, Str(where, ": 'sizes' needs at least 2 entries, got ", sizes.size()));
  for (int s : sizes) Require(s > 0, Str(where, ": layer sizes must be > 0, got ", s));
  Mlp mlp(sizes.front(), std::vector<int>(sizes.begin() + 1, sizes.end() - 1), sizes.back(),
          ParseActivation(activation));
  Require(Index(params.size()) == mlp.num_params(),
          Str(where, ": expected ", mlp.num_params(), " parameters for sizes, got ", params.size()));
  mlp.params_ = Eigen::Map<const Vec>(params.data(), Index(params.size()));
  return mlp;
}

}  // namespace thor::nn
