// Base-class checks shared by every surrogate, option validators, and the factory by type name.
#include "engine/sbo/surrogates/surrogate.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/sha256.h"
#include "engine/sbo/surrogates/ensemble.h"
#include "engine/sbo/surrogates/kriging.h"
#include "engine/sbo/surrogates/polynomial.h"
#include "engine/sbo/surrogates/rbf.h"
#include "engine/sbo/surrogates/rbnn.h"

namespace rotorstudy::sbo {

bool KrigingOptions::IsValid(std::string* why) const {
  const OptionCheck check("FitOptions.kriging", why);
  if (!(std::isfinite(log10_theta_lower) && std::isfinite(log10_theta_upper) &&
        log10_theta_lower < log10_theta_upper))
    return check.Fail(
        "log10_theta_lower", log10_theta_lower,
        fmt::format("must be finite and below log10_theta_upper = {}", log10_theta_upper));
  if (!(p_lower > 0.0 && p_lower <= p_upper && p_upper <= 2.0))
    return check.FailText(
        "p_lower/p_upper", fmt::format("{}/{}", p_lower, p_upper),
        "need 0 < p_lower <= p_upper <= 2 (a valid correlation needs p in (0, 2])");
  if (multistart_candidates < 0)
    return check.Fail("multistart_candidates", multistart_candidates, "must be >= 0");
  if (direct_max_evaluations < 1)
    return check.Fail("direct_max_evaluations", direct_max_evaluations, "must be >= 1");
  if (local_starts < 0) return check.Fail("local_starts", local_starts, "must be >= 0");
  if (local_max_evaluations < 1)
    return check.Fail("local_max_evaluations", local_max_evaluations, "must be >= 1");
  if (!(local_tolerance >= 0.0))
    return check.Fail("local_tolerance", local_tolerance, "must be >= 0");
  if (!(max_condition > 1.0)) return check.Fail("max_condition", max_condition, "must be > 1");
  if (!(log10_nugget_lower < log10_nugget_upper) || !std::isfinite(log10_nugget_lower) ||
      !std::isfinite(log10_nugget_upper))
    return check.Fail(
        "log10_nugget_lower", log10_nugget_lower,
        fmt::format("must be finite and below log10_nugget_upper = {}", log10_nugget_upper));
  if (!(nugget_likelihood_ratio >= 0.0) || !std::isfinite(nugget_likelihood_ratio))
    return check.Fail("nugget_likelihood_ratio", nugget_likelihood_ratio,
                      "must be finite and >= 0");
  return true;
}

bool RbfOptions::IsValid(std::string* why) const {
  const OptionCheck check("FitOptions.rbf", why);
  if (!(tau_lower > 0.0 && tau_lower <= tau_upper && std::isfinite(tau_upper)))
    return check.FailText("tau_lower/tau_upper", fmt::format("{}/{}", tau_lower, tau_upper),
                          "need 0 < tau_lower <= tau_upper, finite");
  if (grid_points < 1) return check.Fail("grid_points", grid_points, "must be >= 1");
  if (refine_iterations < 0)
    return check.Fail("refine_iterations", refine_iterations, "must be >= 0");
  if (!(max_condition > 1.0)) return check.Fail("max_condition", max_condition, "must be > 1");
  return true;
}

bool RbnnOptions::IsValid(std::string* why) const {
  const OptionCheck check("FitOptions.rbnn", why);
  if (!(spread > 0.0 && std::isfinite(spread)))
    return check.Fail("spread", spread, "must be finite and > 0");
  if (!(goal_fraction >= 0.0 && std::isfinite(goal_fraction)))
    return check.Fail("goal_fraction", goal_fraction, "must be finite and >= 0");
  if (max_neurons < 0) return check.Fail("max_neurons", max_neurons, "must be >= 0 (0: no limit)");
  return true;
}

bool PolynomialOptions::IsValid(std::string* why) const {
  if (!(t_threshold >= 0.0 && std::isfinite(t_threshold)))
    return OptionCheck("FitOptions.polynomial", why)
        .Fail("t_threshold", t_threshold, "must be finite and >= 0");
  return true;
}

bool EnsembleOptions::IsValid(std::string* why) const {
  const OptionCheck check("FitOptions.ensemble", why);
  if (!(d1 < 1.0 && d1 >= 0.0)) return check.Fail("d1", d1, "must be in [0, 1) (seed Eq. 7.53)");
  if (!(d2 < 0.0)) return check.Fail("d2", d2, "must be < 0 (seed Eq. 7.53)");
  if (kriging_type != "kriging" && kriging_type != "kriging-general" &&
      kriging_type != "kriging-linear")
    return check.Fail("kriging_type", kriging_type,
                      "must be kriging, kriging-general or kriging-linear");
  return true;
}

bool FitOptions::IsValid(std::string* why) const {
  return kriging.IsValid(why) && rbf.IsValid(why) && rbnn.IsValid(why) && polynomial.IsValid(why) &&
         ensemble.IsValid(why);
}

nlohmann::json FitOptionsToJson(const FitOptions& o) {
  const KrigingOptions& k = o.kriging;
  nlohmann::json j = {
      {"kriging",
       {{"log10_theta_lower", k.log10_theta_lower},
        {"log10_theta_upper", k.log10_theta_upper},
        {"p_lower", k.p_lower},
        {"p_upper", k.p_upper},
        {"global_stage", k.global_stage == GlobalStage::kDirectL ? "direct-l" : "multistart"},
        {"multistart_candidates", k.multistart_candidates},
        {"direct_max_evaluations", k.direct_max_evaluations},
        {"local_starts", k.local_starts},
        {"local_max_evaluations", k.local_max_evaluations},
        {"local_tolerance", k.local_tolerance},
        {"max_condition", k.max_condition}}},
      {"rbf",
       {{"tau_lower", o.rbf.tau_lower},
        {"tau_upper", o.rbf.tau_upper},
        {"grid_points", o.rbf.grid_points},
        {"refine_iterations", o.rbf.refine_iterations},
        {"max_condition", o.rbf.max_condition}}},
      {"rbnn",
       {{"spread", o.rbnn.spread},
        {"goal_fraction", o.rbnn.goal_fraction},
        {"max_neurons", o.rbnn.max_neurons}}},
      {"polynomial", {{"t_threshold", o.polynomial.t_threshold}}},
      {"ensemble",
       {{"d1", o.ensemble.d1}, {"d2", o.ensemble.d2}, {"kriging_type", o.ensemble.kriging_type}}},
  };
  // Written only when on, so that the options of fits recorded before read back unchanged.
  if (k.estimate_nugget) {
    j["kriging"]["estimate_nugget"] = true;
    j["kriging"]["log10_nugget_lower"] = k.log10_nugget_lower;
    j["kriging"]["log10_nugget_upper"] = k.log10_nugget_upper;
    j["kriging"]["nugget_likelihood_ratio"] = k.nugget_likelihood_ratio;
  }
  return j;
}

namespace {

template <typename T>
void ReadField(const nlohmann::json& section, const std::string& name, const std::string& key,
               T* out) {
  if (!section.contains(key)) return;
  try {
    *out = section.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(fmt::format("fit options: {}.{} has the wrong type", name, key));
  }
}

void CheckKeys(const nlohmann::json& section, const std::string& name,
               std::initializer_list<const char*> keys) {
  if (!section.is_object())
    throw InputError(fmt::format("fit options: {} must be an object", name));
  for (const auto& [key, value] : section.items()) {
    bool known = false;
    for (const char* k : keys) known = known || key == k;
    if (!known) throw InputError(fmt::format("fit options: unknown field {}.{}", name, key));
  }
}

}  // namespace

FitOptions FitOptionsFromJson(const nlohmann::json& j) {
  FitOptions o;
  if (!j.is_object()) throw InputError("fit options must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (key != "kriging" && key != "rbf" && key != "rbnn" && key != "polynomial" &&
        key != "ensemble")
      throw InputError(fmt::format("fit options: unknown section {}", key));
  }
  if (j.contains("kriging")) {
    const auto& s = j.at("kriging");
    CheckKeys(s, "kriging",
              {"log10_theta_lower", "log10_theta_upper", "p_lower", "p_upper", "global_stage",
               "multistart_candidates", "direct_max_evaluations", "local_starts",
               "local_max_evaluations", "local_tolerance", "max_condition", "estimate_nugget",
               "log10_nugget_lower", "log10_nugget_upper", "nugget_likelihood_ratio"});
    KrigingOptions& k = o.kriging;
    ReadField(s, "kriging", "log10_theta_lower", &k.log10_theta_lower);
    ReadField(s, "kriging", "log10_theta_upper", &k.log10_theta_upper);
    ReadField(s, "kriging", "p_lower", &k.p_lower);
    ReadField(s, "kriging", "p_upper", &k.p_upper);
    std::string stage = k.global_stage == GlobalStage::kDirectL ? "direct-l" : "multistart";
    ReadField(s, "kriging", "global_stage", &stage);
    if (stage != "multistart" && stage != "direct-l")
      throw InputError(OptionMessage("FitOptions.kriging.global_stage", OptionValue(stage),
                                     "must be multistart or direct-l"));
    k.global_stage = stage == "direct-l" ? GlobalStage::kDirectL : GlobalStage::kMultistart;
    ReadField(s, "kriging", "multistart_candidates", &k.multistart_candidates);
    ReadField(s, "kriging", "direct_max_evaluations", &k.direct_max_evaluations);
    ReadField(s, "kriging", "local_starts", &k.local_starts);
    ReadField(s, "kriging", "local_max_evaluations", &k.local_max_evaluations);
    ReadField(s, "kriging", "local_tolerance", &k.local_tolerance);
    ReadField(s, "kriging", "max_condition", &k.max_condition);
    ReadField(s, "kriging", "estimate_nugget", &k.estimate_nugget);
    ReadField(s, "kriging", "log10_nugget_lower", &k.log10_nugget_lower);
    ReadField(s, "kriging", "log10_nugget_upper", &k.log10_nugget_upper);
    ReadField(s, "kriging", "nugget_likelihood_ratio", &k.nugget_likelihood_ratio);
  }
  if (j.contains("rbf")) {
    const auto& s = j.at("rbf");
    CheckKeys(s, "rbf",
              {"tau_lower", "tau_upper", "grid_points", "refine_iterations", "max_condition"});
    ReadField(s, "rbf", "tau_lower", &o.rbf.tau_lower);
    ReadField(s, "rbf", "tau_upper", &o.rbf.tau_upper);
    ReadField(s, "rbf", "grid_points", &o.rbf.grid_points);
    ReadField(s, "rbf", "refine_iterations", &o.rbf.refine_iterations);
    ReadField(s, "rbf", "max_condition", &o.rbf.max_condition);
  }
  if (j.contains("rbnn")) {
    const auto& s = j.at("rbnn");
    CheckKeys(s, "rbnn", {"spread", "goal_fraction", "max_neurons"});
    ReadField(s, "rbnn", "spread", &o.rbnn.spread);
    ReadField(s, "rbnn", "goal_fraction", &o.rbnn.goal_fraction);
    ReadField(s, "rbnn", "max_neurons", &o.rbnn.max_neurons);
  }
  if (j.contains("polynomial")) {
    const auto& s = j.at("polynomial");
    CheckKeys(s, "polynomial", {"t_threshold"});
    ReadField(s, "polynomial", "t_threshold", &o.polynomial.t_threshold);
  }
  if (j.contains("ensemble")) {
    const auto& s = j.at("ensemble");
    CheckKeys(s, "ensemble", {"d1", "d2", "kriging_type"});
    ReadField(s, "ensemble", "d1", &o.ensemble.d1);
    ReadField(s, "ensemble", "d2", &o.ensemble.d2);
    ReadField(s, "ensemble", "kriging_type", &o.ensemble.kriging_type);
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  return o;
}

const char* ToString(FitTermination t) {
  switch (t) {
    case FitTermination::kNotRun:
      return "not_run";
    case FitTermination::kConverged:
      return "converged";
    case FitTermination::kMaxEvaluations:
      return "max_evaluations";
    case FitTermination::kGoalNotMet:
      return "goal_not_met";
    case FitTermination::kRebuilt:
      return "rebuilt";
  }
  return "unknown";
}

namespace {

void CheckData(const std::string& type, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
               int min_points) {
  if (X.rows() != y.size())
    throw InputError(
        fmt::format("{}: X has {} rows but y has {} entries", type, X.rows(), y.size()));
  if (X.cols() < 1) throw InputError(fmt::format("{}: X has no columns", type));
  if (X.rows() < min_points)
    throw InputError(fmt::format("{}: {} points in {} dimensions; the model needs at least {}",
                                 type, X.rows(), X.cols(), min_points));
  if (!X.allFinite()) throw InputError(fmt::format("{}: X has non-finite entries", type));
  if (!y.allFinite()) throw InputError(fmt::format("{}: y has non-finite entries", type));
}

}  // namespace

FitSummary Surrogate::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                          const FitOptions& options, std::uint64_t seed) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(fmt::format("{}: {}", Type(), why));
  CheckData(Type(), X, y, MinimumPoints(static_cast<int>(X.cols())));
  X_ = X;
  y_ = y;
  fitted_ = false;
  summary_ = DoFit(options, seed);
  summary_.type = Type();
  fitted_ = true;
  return summary_;
}

void Surrogate::Rebuild(const nlohmann::json& description, const Eigen::MatrixXd& X,
                        const Eigen::VectorXd& y) {
  CheckData(Type(), X, y, MinimumPoints(static_cast<int>(X.cols())));
  const int d = description.at("dimension").get<int>();
  if (d != X.cols())
    throw InputError(
        fmt::format("{} description is for {} inputs, data has {}", Type(), d, X.cols()));
  X_ = X;
  y_ = y;
  summary_ = FitSummary();
  summary_.type = Type();
  DoRebuild(description);
  summary_.termination = FitTermination::kRebuilt;
  summary_.message = "rebuilt from description";
  fitted_ = true;
}

void Surrogate::CheckPoint(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != X_.cols())
    throw InputError(
        fmt::format("{}: point has {} entries, model has {} inputs", Type(), x.size(), X_.cols()));
}

Eigen::VectorXd Surrogate::PredictMany(const Eigen::MatrixXd& X) const {
  Eigen::VectorXd out(X.rows());
  Eigen::VectorXd row(X.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    row = X.row(i).transpose();
    out[i] = Predict(row);
  }
  return out;
}

double Surrogate::PredictVariance(const Eigen::Ref<const Eigen::VectorXd>&) const {
  throw InputError(fmt::format("{} defines no prediction variance", Type()));
}

Eigen::VectorXd Surrogate::LeaveOneOutPredictions() const {
  const nlohmann::json description = Describe();
  const Eigen::Index n = X_.rows();
  Eigen::VectorXd out(n);
  Eigen::MatrixXd Xi(n - 1, X_.cols());
  Eigen::VectorXd yi(n - 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index r = 0, w = 0; r < n; ++r) {
      if (r == i) continue;
      Xi.row(w) = X_.row(r);
      yi[w++] = y_[r];
    }
    const auto model = RebuildSurrogate(description, Xi, yi);
    out[i] = model->Predict(X_.row(i).transpose());
  }
  return out;
}

const std::vector<std::string>& SurrogateTypeNames() {
  static const std::vector<std::string> kNames = {
      "poly", "poly-reduced", "kriging",  "kriging-general", "kriging-linear",
      "rbf",  "rbnn",         "ensemble", "ensemble-reduced"};
  return kNames;
}

std::unique_ptr<Surrogate> MakeSurrogate(std::string_view type) {
  if (type == "poly") return std::make_unique<PolynomialSurrogate>(false);
  if (type == "poly-reduced") return std::make_unique<PolynomialSurrogate>(true);
  if (type == "kriging") return std::make_unique<KrigingSurrogate>(KrigingTrend::kConstant, false);
  if (type == "kriging-general")
    return std::make_unique<KrigingSurrogate>(KrigingTrend::kConstant, true);
  if (type == "kriging-linear")
    return std::make_unique<KrigingSurrogate>(KrigingTrend::kLinear, false);
  if (type == "rbf") return std::make_unique<RbfSurrogate>();
  if (type == "rbnn") return std::make_unique<RbnnSurrogate>();
  if (type == "ensemble") return std::make_unique<EnsembleSurrogate>(false);
  if (type == "ensemble-reduced") return std::make_unique<EnsembleSurrogate>(true);
  std::string names;
  for (const auto& n : SurrogateTypeNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown surrogate type '{}' (valid: {})", type, names));
}

std::unique_ptr<Surrogate> FitSurrogate(std::string_view type, const Eigen::MatrixXd& X,
                                        const Eigen::VectorXd& y, const FitOptions& options,
                                        std::uint64_t seed) {
  auto s = MakeSurrogate(type);
  s->Fit(X, y, options, seed);
  return s;
}

std::unique_ptr<Surrogate> RebuildSurrogate(const nlohmann::json& description,
                                            const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (!description.is_object() || !description.contains("type") ||
      !description.at("type").is_string())
    throw InputError("surrogate description has no \"type\"");
  auto s = MakeSurrogate(description.at("type").get<std::string>());
  try {
    s->Rebuild(description, X, y);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{} description is malformed: {}", s->Type(), e.what()));
  }
  return s;
}

std::string DataFingerprint(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  std::string bytes;
  bytes.append(reinterpret_cast<const char*>(X.data()),
               static_cast<std::size_t>(X.size()) * sizeof(double));
  bytes.append(reinterpret_cast<const char*>(y.data()),
               static_cast<std::size_t>(y.size()) * sizeof(double));
  return Sha256Hex(bytes);
}

}  // namespace rotorstudy::sbo
