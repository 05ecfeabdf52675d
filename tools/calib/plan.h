// Planning the next views: which robot poses to add to a calibrated dataset
// so that the largest standard deviation of the two unknowns shrinks most
// (`handeye plan`, io/formats/FORMATS.md "Planning: plan.yaml").
//
// The model: each candidate's corners are predicted by projecting the
// target through the current estimate (robot pose -> X, Y -> camera); a
// corner counts when it is in front of the camera, inside the image and
// seen at a usable angle (its line of sight at most max_view_angle_deg from
// the target's normal). The information a view adds is that of the
// calibration's own noise model at the current estimate
// (refine/view_information.h): its corners whitened by the estimated pixel
// sigma and, when the model has a robot component, reduced by the robot
// error the new view brings (its correction block marginalised at the
// estimated robot sigma). The information of the views so far is the
// inverse of the calibration's covariance of the two unknowns; the
// predicted covariance after adding views is the inverse of the sum.
// The criterion aims at the QA verdict's two std checks: the largest
// standard deviation of any rotation component of the two unknowns divided
// by max_rotation_std_deg, plus the largest of any translation component
// divided by max_translation_std_mm. (The larger of the two alone leaves
// the other unattended: on the simulated scenes of the tests, planning on it
// cut the translation std no more than random picks in one setup.)
// Views are picked greedily, then improved by exchanges (one selected view
// for one left out) while the final criterion drops, and listed in the
// order in which they help most.
#ifndef HANDEYE_TOOLS_CALIB_PLAN_H_
#define HANDEYE_TOOLS_CALIB_PLAN_H_

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/target.h"
#include "refine/refinement.h"
#include "refine/view_information.h"
#include "tools/calib/pipeline.h"

namespace handeye {

struct PlanOptions {
  int count = 5;                        // views to select, >= 1
  double max_rotation_std_deg = 0.1;    // QA limit: rotation normaliser
  double max_translation_std_mm = 1.0;  // QA limit: translation normaliser
  // A corner is usable when the angle between its line of sight and the
  // target's normal is at most this (degrees, in (0, 90)): beyond it corner
  // detection degrades fast.
  double max_view_angle_deg = 60.0;
  double image_margin_px = 10.0;  // corners this close to the border count
                                  // as outside
  int min_corners = 6;            // a candidate seeing fewer is skipped

  bool IsValid(std::string* error) const;
};

// The current state of the calibration that the plan starts from.
struct PlanProblem {
  Setup setup = Setup::kEyeInHand;
  CameraModel camera;
  TargetSpec target;
  std::optional<RobotModel> robot;  // for candidates given as joints
  Rigid3d robot_side;               // the current estimate of X
  Rigid3d world_side;               // and of Y
  // The noise a new view carries: the calibration's estimated pixel sigma
  // and robot component (refine/noise_model.h).
  ViewNoise noise;
  // The information of the views collected so far.
  InformationMatrix information = InformationMatrix::Zero();
  // Those views (ids and robot data): their ids are taken, and their
  // neighbourhood is where candidates are sampled without a candidate file.
  std::vector<Sample> views;
};

// Builds the problem from the views the calibration used (`used`: camera
// with intrinsics, target, corners), its estimate and its noise model, the
// information of the views summed under that model. Returns false with
// *error when a view has no robot pose (or no joints for the joints model)
// or a corner would lie behind the camera.
bool MakePlanProblem(const Dataset& used, const Rigid3d& robot_side,
                     const Rigid3d& world_side, const ViewNoise& noise,
                     PlanProblem* problem, std::string* error);
// The pixel-only model at `pixel_sigma` (px).
bool MakePlanProblem(const Dataset& used, const Rigid3d& robot_side,
                     const Rigid3d& world_side, double pixel_sigma,
                     PlanProblem* problem, std::string* error);

// The noise model of a refinement (its summary's noise_model and
// components) as the noise of a new view. False with *error when the
// summary lacks a component the model needs.
bool ViewNoiseOfRefinement(const RefineSummary& summary, ViewNoise* noise,
                           std::string* error);

// The 12 x 12 information of the two unknowns from a refinement's
// covariance (the inverse of its block of the two unknowns, by label).
// False when the covariance is not ok or that block is not invertible.
bool InformationOfCovariance(Setup setup, const CovarianceReport& covariance,
                             InformationMatrix* information);

// The plan's problem from a calibration (tools/calib/calibrate.h): the views
// it kept (`dataset` and `records` as Calibrate leaves them, the views the
// refinement rejected left out), the refined estimate, camera and robot,
// the refinement's noise model, and the information of the views so far
// from its covariance (summed under the noise model when the covariance is
// not available). Every id of `dataset` is taken.
bool PlanProblemOfCalibration(const Dataset& dataset,
                              const std::vector<ViewRecord>& records,
                              const RefineResult& refined,
                              const RefineSummary& summary,
                              PlanProblem* problem, std::string* error);

// The largest standard deviations of a 12 x 12 covariance of the two
// unknowns (formats.md tangent), and the criterion value.
struct PlanSigmas {
  double max_rotation_std_deg = 0.0;
  double max_translation_std_mm = 0.0;
  double criterion = 0.0;  // the two, each over its limit, summed; +inf
                           // when the information is singular
};
PlanSigmas SigmasOfInformation(const InformationMatrix& information,
                               const PlanOptions& options);

// The target corners a view from `base_from_flange` would see, predicted
// with the problem's estimate. Returns false with *reason when fewer than
// options.min_corners are usable (saying how many and why not).
bool PredictCorners(const PlanProblem& problem,
                    const Rigid3d& base_from_flange,
                    const PlanOptions& options,
                    std::vector<Eigen::Vector3d>* corners_in_target,
                    std::string* reason);

struct PlannedView {
  std::string id;
  Rigid3d base_from_flange;
  std::optional<std::vector<double>> joints;  // when the candidate gave them
  int corners = 0;                            // predicted usable corners
  // Predicted after adding this view and all before it.
  PlanSigmas sigmas;
};

struct SkippedCandidate {
  std::string id;
  std::string reason;
};

struct PlanResult {
  std::string criterion;  // e.g. "largest std, rotation / 0.1 deg plus ..."
  PlanSigmas current;     // the views collected so far
  std::vector<PlannedView> selected;  // in the order to collect them
  std::vector<SkippedCandidate> skipped;
  std::vector<std::string> notes;  // e.g. a shorter plan than asked
  int usable = 0;                  // candidates that would see the target
};

// Picks options.count of `candidates` (samples with an id and
// base_from_flange or joints; anything else they carry is ignored).
// Returns false with *error naming the sample id for a candidate without
// robot data, with joints but no robot model (or the wrong number), an id
// used twice or already used by the problem's views, and for invalid
// options. Fewer usable candidates than options.count is not an error: the
// plan is shorter and says so in notes.
bool PlanNextViews(const PlanProblem& problem,
                   const std::vector<Sample>& candidates,
                   const PlanOptions& options, PlanResult* result,
                   std::string* error);

// How to make candidates when none are given.
struct CandidateSampling {
  int samples = 60;  // candidates that see the target, >= 1
  uint64_t seed = 1;
  // Per joint [lower, upper], radians. When given (one pair per joint of the
  // problem's robot), candidates are joint configurations drawn uniformly
  // within them. Empty: the neighbourhood of the problem's views.
  std::vector<std::pair<double, double>> joint_limits;
  // Neighbourhood of a view with joints: every joint moved uniformly by up
  // to this (degrees).
  double joint_step_deg = 20.0;
  // Neighbourhood of a view with a pose only: the camera (eye_in_hand) or
  // the target (eye_to_hand) turned about the target's centre by up to
  // rotation_step_deg about a random axis and moved by up to
  // translation_step_mm per axis.
  double rotation_step_deg = 25.0;
  double translation_step_mm = 100.0;
  int max_attempts_per_sample = 100;
};

// Samples up to sampling.samples candidates that see the target (by
// PredictCorners with `options`), ids "p001", "p002", ... (skipping ids of
// the problem's views). *how says how they were drawn, for the plan's notes.
// Returns false with *error when the sampling settings are invalid, the
// limits do not match the robot, or there is nothing to sample from.
bool SampleCandidates(const PlanProblem& problem,
                      const CandidateSampling& sampling,
                      const PlanOptions& options,
                      std::vector<Sample>* candidates, std::string* how,
                      std::string* error);

// For the QA report when the verdict fails on sigma: the options.count
// views (the report asks for 3) from the neighbourhood of the dataset's own
// views that would most reduce the criterion, with the predicted std after
// each. As SampleCandidates (default sampling, `seed`) followed by
// PlanNextViews; notes start with how the candidates were drawn.
bool SuggestNextViews(const PlanProblem& problem, const PlanOptions& options,
                      uint64_t seed, PlanResult* result, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_PLAN_H_
