#include "synthesis/enums.h"

#include "solvers/common/errors.h"

namespace concord::synthesis {

std::string ToString(Form form) {
  switch (form) {
    case Form::kForm8: return "form8";
    case Form::kProof: return "proof";
  }
  CONCORD_THROW_UNLESS(false, "unknown Form");
}

std::string ToString(Objective objective) {
  switch (objective) {
    case Objective::kFeasible: return "feasible";
    case Objective::kMaxQmin: return "max-qmin";
    case Objective::kMaxRate: return "max-rate";
    case Objective::kMinTrace: return "min-trace";
    case Objective::kMinCond: return "min-cond";
  }
  CONCORD_THROW_UNLESS(false, "unknown Objective");
}

std::string ToString(Status status) {
  switch (status) {
    case Status::kOptimal: return "optimal";
    case Status::kFeasible: return "feasible";
    case Status::kInfeasible: return "infeasible";
    case Status::kUnbounded: return "unbounded";
    case Status::kFailed: return "failed";
  }
  CONCORD_THROW_UNLESS(false, "unknown Status");
}

std::string ToString(BackendKind kind) {
  switch (kind) {
    case BackendKind::kRiccati: return "riccati";
    case BackendKind::kGradient: return "gradient";
    case BackendKind::kDerivativeFree: return "derivative-free";
    case BackendKind::kSemidefinite: return "semidefinite";
  }
  CONCORD_THROW_UNLESS(false, "unknown BackendKind");
}

const std::vector<Form>& AllForms() {
  static const std::vector<Form> v = {Form::kForm8, Form::kProof};
  return v;
}

const std::vector<Objective>& AllObjectives() {
  static const std::vector<Objective> v = {Objective::kFeasible, Objective::kMaxQmin, Objective::kMaxRate,
                                           Objective::kMinTrace, Objective::kMinCond};
  return v;
}

namespace {
template <class E>
std::vector<std::string> Names(const std::vector<E>& all) {
  std::vector<std::string> out;
  for (E e : all) out.push_back(ToString(e));
  return out;
}

template <class E>
std::optional<E> FromString(const std::vector<E>& all, std::string_view name) {
  for (E e : all)
    if (ToString(e) == name) return e;
  return std::nullopt;
}
}  // namespace

const std::vector<std::string>& FormNames() {
  static const std::vector<std::string> v = Names(AllForms());
  return v;
}

const std::vector<std::string>& ObjectiveNames() {
  static const std::vector<std::string> v = Names(AllObjectives());
  return v;
}

std::optional<Form> FormFromString(std::string_view name) { return FromString(AllForms(), name); }

std::optional<Objective> ObjectiveFromString(std::string_view name) { return FromString(AllObjectives(), name); }

std::string ExpectedOneOf(const std::vector<std::string>& names) {
  std::string out = "expected ";
  for (std::size_t k = 0; k < names.size(); ++k)
    out += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return out;
}

Form ParseForm(std::string_view name, const std::string& source, const std::string& field) {
  if (const auto f = FormFromString(name)) return *f;
  throw InputError(source, field, ExpectedOneOf(FormNames()));
}

Objective ParseObjective(std::string_view name, const std::string& source, const std::string& field) {
  if (const auto o = ObjectiveFromString(name)) return *o;
  throw InputError(source, field, ExpectedOneOf(ObjectiveNames()));
}

}  // namespace concord::synthesis
