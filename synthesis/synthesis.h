// Gain synthesis per agent: a P_i > 0 satisfying a matrix inequality of DESIGN.md ("Synthesis"),
// found by a backend (Ipopt, NLopt, the Riccati equation), then certified independently.
//
// Composed, not switched (docs/synthesis.md): a condition form (forms/) and an objective
// (objectives/) are pieces; a formulation (formulations/) assembles them into one NLP problem
// for the backend (backends/, a registry) that solves it; SynthesizeAgent runs a request.
#pragma once

#include "synthesis/axis_decoupling.h"
#include "synthesis/backends/backend.h"
#include "synthesis/certify.h"
#include "synthesis/enums.h"
#include "synthesis/forms/form.h"
#include "synthesis/forms/form8.h"
#include "synthesis/options.h"

namespace concord::synthesis {

// Checks the request (InputError for a backend that cannot take it, e.g. care with form8, a
// non-positive qmin or epsilon; DimensionError for mismatched sizes), then: an answer known
// without a solver (the form's Analytic), or the backend's; K and Gamma from P. (A, B) must be
// stabilisable.
AgentResult SynthesizeAgent(int robot, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const SynthOptions& options);

}  // namespace concord::synthesis
