// The names of synthesis: condition forms, objectives, result statuses and backend kinds, as enums
// inside the code. A name is parsed once, where the user wrote it (ParseForm, ParseObjective, with
// an InputError naming the field and the allowed values), and printed with ToString, whose strings
// are the ones every output has always carried.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace concord::synthesis {

// form8: A P + P Aᵀ − 2 B Bᵀ < −Q (as printed). proof: Aᵀ P + P A − 2 P B Bᵀ P < −Q (what the
// proof uses with K = −Bᵀ P).
enum class Form { kForm8, kProof };

enum class Objective {
  kFeasible,  // any P meeting the condition for the requested Q
  kMaxQmin,   // the largest λ_min(Q) (Q = q I); with normalise, under λ_max(P) <= 1
  kMaxRate,   // the largest η = λ_min(Q) / λ_max(P) with λ_min(Q) above a floor (Remark 2)
  kMinTrace,  // the least tr P
  kMinCond,   // the least condition number of P
};

enum class Status { kOptimal, kFeasible, kInfeasible, kUnbounded, kFailed };

// What a backend needs from a formulation.
enum class BackendKind {
  kRiccati,         // solves the proof form's Riccati equation; no NLP
  kGradient,        // an NLP solver with exact derivatives (Cholesky-slack formulation)
  kDerivativeFree,  // an NLP solver without derivatives (minor or eigenvalue formulation)
  kSemidefinite,    // a primal-dual SDP solver on the request as one SDP (formulations/sdp.h)
};

std::string ToString(Form form);
std::string ToString(Objective objective);
std::string ToString(Status status);
std::string ToString(BackendKind kind);

inline std::ostream& operator<<(std::ostream& os, Form v) { return os << ToString(v); }
inline std::ostream& operator<<(std::ostream& os, Objective v) { return os << ToString(v); }
inline std::ostream& operator<<(std::ostream& os, Status v) { return os << ToString(v); }
inline std::ostream& operator<<(std::ostream& os, BackendKind v) { return os << ToString(v); }

// Every value, in the order of the enum.
const std::vector<Form>& AllForms();
const std::vector<Objective>& AllObjectives();
const std::vector<std::string>& FormNames();       // form8, proof
const std::vector<std::string>& ObjectiveNames();  // feasible, max-qmin, max-rate, min-trace, min-cond

// Empty when the name is not one of them.
std::optional<Form> FormFromString(std::string_view name);
std::optional<Objective> ObjectiveFromString(std::string_view name);

// The value a name denotes; InputError(source, field, "expected form8 or proof") otherwise.
Form ParseForm(std::string_view name, const std::string& source = "", const std::string& field = "form");
Objective ParseObjective(std::string_view name, const std::string& source = "",
                         const std::string& field = "objective");

// "expected a, b or c": the refusal of a name that is not one of names.
std::string ExpectedOneOf(const std::vector<std::string>& names);

}  // namespace concord::synthesis

// fmt prints the enums as ToString does.
template <>
struct fmt::formatter<concord::synthesis::Form> : fmt::formatter<std::string_view> {
  auto format(concord::synthesis::Form v, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(concord::synthesis::ToString(v), ctx);
  }
};
template <>
struct fmt::formatter<concord::synthesis::Objective> : fmt::formatter<std::string_view> {
  auto format(concord::synthesis::Objective v, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(concord::synthesis::ToString(v), ctx);
  }
};
template <>
struct fmt::formatter<concord::synthesis::Status> : fmt::formatter<std::string_view> {
  auto format(concord::synthesis::Status v, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(concord::synthesis::ToString(v), ctx);
  }
};
