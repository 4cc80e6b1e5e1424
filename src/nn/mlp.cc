#include "thor/nn/mlp.h"

#include <algorithm>
#include <cmath>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"
#include "thor/core/product_blocking.h"
#include "dense_kernels.h"

namespace thor::nn {

int64_t MlpParamCount(const std::vector<int>& sizes, int64_t limit) {
  int64_t total = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    THOR_CHECK_GT(sizes[l], 0);
    THOR_CHECK_GT(sizes[l + 1], 0);
    // each term is below 2^62, and the sum stays below 2^63 while it is <= limit
    total += int64_t(sizes[l + 1]) * (int64_t(sizes[l]) + 1);
    if (total > limit) return -1;
  }
  return total;
}

Mlp::Mlp(int in_dim, const std::vector<int>& hidden, int out_dim, Activation activation)
    : activation_(activation) {
  UseFixedProductBlocking();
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

void Mlp::ConvertParams() {
  if (precision_ == Precision::kFloat32)
    params32_ = params_.cast<float>();
  else
    params32_.resize(0);
}

void Mlp::set_precision(Precision precision) {
  precision_ = precision;
  ConvertParams();
}

void Mlp::set_params(const Eigen::Ref<const Vec>& params) {
  THOR_CHECK_EQ(params.size(), params_.size());
  params_ = params;
  ConvertParams();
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
  ConvertParams();
}

namespace {

template <typename T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// Columns per block: products run on blocks of the batch so that activations and Eigen's packing
// buffers stay in cache whatever the batch size.
constexpr Index kBlock = 256;

// A view of the first `cols` columns of m, which is (re)allocated only to grow, with slack.
template <typename M>
Eigen::Block<M, Eigen::Dynamic, Eigen::Dynamic, true> GrowTo(M* m, Index rows, Index cols) {
  if (m->rows() != rows || m->cols() < cols) m->resize(rows, cols + cols / 4);
  return m->leftCols(cols);
}

template <typename T>
void ApplyActivation(Activation activation, Eigen::Ref<MatT<T>> z) {
  if (activation == Activation::kTanh) {
    for (Index j = 0; j < z.cols(); ++j) kernels::Tanh(z.col(j).data(), z.rows());
  } else {
    z.array() = z.array().max(T(0));
  }
}

// A read-only view of a block (both arms of a conditional as the same type, without copies).
template <typename T, class Block>
Eigen::Ref<const MatT<T>> ConstBlock(const Block& block) {
  return Eigen::Ref<const MatT<T>>(block);
}

// g *= act'(z), from the activation a = act(z).
template <typename T>
void MultiplyDerivative(Activation activation, const Eigen::Ref<const MatT<T>>& a, Eigen::Ref<MatT<T>> g) {
  if (activation == Activation::kTanh)
    g.array() *= T(1) - a.array().square();
  else
    g.array() *= (a.array() > T(0)).template cast<T>();
}

// The passes of the network `net` in arithmetic T, on `params`: net's parameters in T, in net's layout.
template <typename T>
class Passes {
 public:
  Passes(const Mlp& net, const T* params)
      : net_(net), sizes_(net.sizes()), activation_(net.activation()), params_(params) {}

  void Forward(const Eigen::Ref<const MatT<T>>& x, internal::MlpBuffers<T>* ws) const {
    const Index n = x.cols();
    const int L = num_layers();
    ws->act.resize(L);
    for (int l = 0; l < L; ++l) GrowTo(&ws->act[l], sizes_[l + 1], n);
    for (Index c = 0; c < n; c += kBlock) {
      const Index w = std::min(kBlock, n - c);
      for (int l = 0; l < L; ++l) {
        Eigen::Ref<MatT<T>> z = ws->act[l].middleCols(c, w);
        const Eigen::Ref<const MatT<T>> in =
            (l == 0) ? ConstBlock<T>(x.middleCols(c, w)) : ConstBlock<T>(ws->act[l - 1].middleCols(c, w));
        const bool hidden = l < L - 1;
        // z_l = W_l a_{l-1} + b_l, a_l = act(z_l)
        if (kernels::RowsSupported<T>(z.rows())) {
          const bool fuse_tanh = hidden && activation_ == Activation::kTanh;
          kernels::Gemm<T>(fuse_tanh ? kernels::Epilogue::kBiasTanh : kernels::Epilogue::kBias, W(l).data(),
                           z.rows(), in.rows(), in.data(), in.outerStride(), w, z.data(), z.outerStride(),
                           b(l).data());
          if (hidden && !fuse_tanh) ApplyActivation<T>(activation_, z);
        } else {
          z.noalias() = W(l) * in;
          z.colwise() += b(l);
          if (hidden) ApplyActivation<T>(activation_, z);
        }
      }
    }
  }

  void Backward(const Eigen::Ref<const MatT<T>>& x, internal::MlpBuffers<T>* ws,
                const Eigen::Ref<const MatT<T>>& grad_out, T* grad_params_data, Index num_params,
                MatT<T>* grad_x) const {
    const int L = num_layers();
    const Index n = x.cols();
    ws->grad.resize(L);
    for (int l = 0; l < L; ++l) ws->grad[l].resize(sizes_[l + 1], kBlock);
    if (grad_x != nullptr) grad_x->resize(sizes_[0], n);
    // W_l^T, so that the kernels find the columns of g_{l-1} = W_l^T g_l contiguous
    ws->weights_t.resize(L);
    for (int l = 1; l < L; ++l)
      if (kernels::RowsSupported<T>(sizes_[l])) ws->weights_t[l] = W(l).transpose();
    Eigen::Map<VecT<T>> grad_params(grad_params_data, num_params);
    grad_params.setZero();
    for (Index c = 0; c < n; c += kBlock) {
      const Index w = std::min(kBlock, n - c);
      ws->grad[L - 1].leftCols(w) = grad_out.middleCols(c, w);
      for (int l = L - 1; l >= 0; --l) {
        Eigen::Ref<MatT<T>> g = ws->grad[l].leftCols(w);
        const Eigen::Ref<const MatT<T>> in =
            (l == 0) ? ConstBlock<T>(x.middleCols(c, w)) : ConstBlock<T>(ws->act[l - 1].middleCols(c, w));
        Eigen::Map<MatT<T>> dW(grad_params_data + net_.weight_offset(l), sizes_[l + 1], sizes_[l]);
        Eigen::Map<VecT<T>> db(grad_params_data + net_.bias_offset(l), sizes_[l + 1]);
        // dL/dW_l += g_l a_{l-1}^T, dL/db_l += sum_j g_l
        if (kernels::RowsSupported<T>(g.rows()))
          kernels::AddOuterProducts<T>(g.data(), g.rows(), g.outerStride(), in.data(), in.rows(), in.outerStride(),
                                       w, dW.data());
        else
          dW.noalias() += g * in.transpose();
        db += g.rowwise().sum();
        if (l == 0) {
          if (grad_x != nullptr) grad_x->middleCols(c, w).noalias() = W(0).transpose() * g;
          break;
        }
        // g_{l-1} = (W_l^T g_l) * act'(z_{l-1})
        Eigen::Ref<MatT<T>> gp = ws->grad[l - 1].leftCols(w);
        const Eigen::Ref<const MatT<T>> a = ws->act[l - 1].middleCols(c, w);
        if (kernels::RowsSupported<T>(gp.rows()) && activation_ == Activation::kTanh) {
          THOR_CHECK_EQ(a.outerStride(), gp.outerStride());
          kernels::Gemm<T>(kernels::Epilogue::kTanhGrad, ws->weights_t[l].data(), gp.rows(), g.rows(), g.data(),
                           g.outerStride(), w, gp.data(), gp.outerStride(), nullptr, a.data());
        } else {
          gp.noalias() = W(l).transpose() * g;
          MultiplyDerivative<T>(activation_, a, gp);
        }
      }
    }
  }

  void Jvp(const Eigen::Ref<const MatT<T>>& x, internal::MlpBuffers<T>* ws, const T* v,
           Eigen::Ref<MatT<T>> out_tangent) const {
    const int L = num_layers();
    const Index n = x.cols();
    ws->tangent.resize(L);
    for (int l = 0; l < L; ++l) ws->tangent[l].resize(sizes_[l + 1], kBlock);
    for (Index c = 0; c < n; c += kBlock) {
      const Index w = std::min(kBlock, n - c);
      for (int l = 0; l < L; ++l) {
        Eigen::Map<const MatT<T>> dW(v + net_.weight_offset(l), sizes_[l + 1], sizes_[l]);
        Eigen::Map<const VecT<T>> db(v + net_.bias_offset(l), sizes_[l + 1]);
        Eigen::Ref<MatT<T>> t = ws->tangent[l].leftCols(w);
        // dz_l = dW_l a_{l-1} + W_l da_{l-1} + db_l, with da_{l-1} = act'(z_{l-1}) dz_{l-1}
        const Eigen::Ref<const MatT<T>> in =
            (l == 0) ? ConstBlock<T>(x.middleCols(c, w)) : ConstBlock<T>(ws->act[l - 1].middleCols(c, w));
        if (l > 0) MultiplyDerivative<T>(activation_, in, ws->tangent[l - 1].leftCols(w));
        if (kernels::RowsSupported<T>(t.rows())) {
          kernels::Gemm<T>(kernels::Epilogue::kBias, dW.data(), t.rows(), in.rows(), in.data(), in.outerStride(), w,
                           t.data(), t.outerStride(), db.data());
          if (l > 0) {
            const Eigen::Ref<const MatT<T>> tp = ws->tangent[l - 1].leftCols(w);
            kernels::Gemm<T>(kernels::Epilogue::kAdd, W(l).data(), t.rows(), tp.rows(), tp.data(), tp.outerStride(),
                             w, t.data(), t.outerStride());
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

 private:
  int num_layers() const { return net_.num_layers(); }
  Eigen::Map<const MatT<T>> W(int l) const { return {params_ + net_.weight_offset(l), sizes_[l + 1], sizes_[l]}; }
  Eigen::Map<const VecT<T>> b(int l) const { return {params_ + net_.bias_offset(l), sizes_[l + 1]}; }

  const Mlp& net_;
  const std::vector<int>& sizes_;
  Activation activation_;
  const T* params_;
};

}  // namespace

void Mlp::Forward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, Input input) const {
  THOR_CHECK_EQ(x.rows(), in_dim());
  const Index n = x.cols();
  if (input == Input::kAsLastForward) {
    THOR_CHECK_EQ(ws->cols, n);
    THOR_CHECK(ws->precision == precision_);
  }
  ws->cols = n;
  ws->precision = precision_;
  if (precision_ == Precision::kFloat64) {
    Passes<double>(*this, params_.data()).Forward(x, &ws->f64);
    return;
  }
  internal::MlpBuffers<float>& f = ws->f32;
  if (input == Input::kNew) GrowTo(&f.x, in_dim(), n) = x.cast<float>();
  Passes<float>(*this, params32_.data()).Forward(f.x.leftCols(n), &f);
  GrowTo(&ws->output32, out_dim(), n) = f.act.back().leftCols(n).cast<double>();
}

Mat Mlp::Predict(const Eigen::Ref<const Mat>& x) const {
  MlpWorkspace ws;
  Forward(x, &ws);
  return ws.output();
}

void Mlp::Backward(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Mat>& grad_out,
                   Eigen::Ref<Vec> grad_params, Mat* grad_x) const {
  const Index n = x.cols();
  THOR_CHECK_EQ(grad_out.rows(), out_dim());
  THOR_CHECK_EQ(grad_out.cols(), n);
  THOR_CHECK_EQ(ws->cols, n);
  THOR_CHECK(ws->precision == precision_);
  THOR_CHECK_EQ(grad_params.size(), num_params());
  if (precision_ == Precision::kFloat64) {
    Passes<double>(*this, params_.data())
        .Backward(x, &ws->f64, grad_out, grad_params.data(), num_params(), grad_x);
    return;
  }
  internal::MlpBuffers<float>& f = ws->f32;
  GrowTo(&f.grad_out, out_dim(), n) = grad_out.cast<float>();
  f.grad_params.resize(num_params());
  Passes<float>(*this, params32_.data())
      .Backward(f.x.leftCols(n), &f, f.grad_out.leftCols(n), f.grad_params.data(), num_params(),
                grad_x != nullptr ? &f.grad_x : nullptr);
  grad_params = f.grad_params.cast<double>();
  if (grad_x != nullptr) *grad_x = f.grad_x.cast<double>();
}

void Mlp::Jvp(const Eigen::Ref<const Mat>& x, MlpWorkspace* ws, const Eigen::Ref<const Vec>& v,
              Eigen::Ref<Mat> out_tangent) const {
  const Index n = x.cols();
  THOR_CHECK_EQ(v.size(), num_params());
  THOR_CHECK_EQ(out_tangent.rows(), out_dim());
  THOR_CHECK_EQ(out_tangent.cols(), n);
  THOR_CHECK_EQ(ws->cols, n);
  THOR_CHECK(ws->precision == precision_);
  if (precision_ == Precision::kFloat64) {
    Passes<double>(*this, params_.data()).Jvp(x, &ws->f64, v.data(), out_tangent);
    return;
  }
  internal::MlpBuffers<float>& f = ws->f32;
  f.direction = v.cast<float>();
  Eigen::Ref<MatT<float>> t = GrowTo(&f.out_tangent, out_dim(), n);
  Passes<float>(*this, params32_.data()).Jvp(f.x.leftCols(n), &f, f.direction.data(), t);
  out_tangent = t.cast<double>();
}

std::string Mlp::ToJsonString() const {
  Json j;
  j["sizes"] = sizes_;
  j["activation"] = EnumName(activation_);
  j["precision"] = EnumName(precision_);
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
  RejectUnknownKeys(j, {"sizes", "activation", "precision", "params"}, where);
  std::vector<int> sizes;
  std::string activation = "tanh", precision = "float64";
  std::vector<double> params;
  ReadKey(j, "sizes", &sizes, where);
  ReadKey(j, "activation", &activation, where);
  ReadKey(j, "precision", &precision, where);
  ReadKey(j, "params", &params, where);
  Require(sizes.size() >= 2, Str(where, ": 'sizes' needs at least 2 entries, got ", sizes.size()));
  for (int s : sizes) Require(s > 0, Str(where, ": layer sizes must be > 0, got ", s));
  // before the network is allocated: the sizes must fit the parameters given
  const int64_t needed = MlpParamCount(sizes, static_cast<int64_t>(params.size()));
  Require(needed == static_cast<int64_t>(params.size()),
          Str(where, ": expected ", needed < 0 ? "more than the given" : std::to_string(needed),
              " parameters for sizes, got ", params.size()));
  Mlp mlp(sizes.front(), std::vector<int>(sizes.begin() + 1, sizes.end() - 1), sizes.back(),
          ParseEnum<Activation>(activation));
  try {
    mlp.set_precision(ParseEnum<Precision>(precision));
  } catch (const Error& e) {
    throw Error(Str(where, ": ", e.what()));
  }
  mlp.set_params(Eigen::Map<const Vec>(params.data(), Index(params.size())));
  return mlp;
}

}  // namespace thor::nn
