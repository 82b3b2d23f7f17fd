#include "replay_commands.h"

#include <algorithm>
#include <cmath>

namespace pathwarp {
namespace {

double Clamp(const mjModel* m, int actuator, double value) {
  if (!m->actuator_ctrllimited[actuator]) return value;
  return std::clamp(value, m->actuator_ctrlrange[2 * actuator],
                    m->actuator_ctrlrange[2 * actuator + 1]);
}

}  // namespace

ServoLead ComputeServoLead(const mjModel* m, const mjData* d, const ReplayIds& ids,
                           const WheelCommandMap& map) {
  ServoLead lead;
  const int n = map.num_wheels();
  lead.steer_rate.assign(n, 0);
  lead.steer_accel.assign(n, 0);
  lead.drive_rate.assign(n, 0);
  int driven = 0;
  for (int i = 0; i < n; ++i) driven += ids.drive_actuator[i] >= 0 ? 1 : 0;
  const double mass = m->body_subtreemass[ids.bodies[0]];
  for (int i = 0; i < n; ++i) {
    if (ids.steer_actuator[i] >= 0) {
      const double kp = m->actuator_gainprm[mjNGAIN * ids.steer_actuator[i]];
      const int dof = ids.steer_dof[i];
      lead.steer_rate[i] = m->dof_damping[dof] / kp;
      lead.steer_accel[i] = d->qM[m->dof_Madr[dof]] / kp;
    }
    if (ids.drive_actuator[i] >= 0) {
      const int a = ids.drive_actuator[i];
      const double kv = m->actuator_gainprm[mjNGAIN * a];
      const int dof = m->jnt_dofadr[m->actuator_trnid[2 * a]];
      const double r = map.wheels()[i].rolling_radius;
      // the wheel's own inertia and armature plus its share of the vehicle's mass
      const double inertia = d->qM[m->dof_Madr[dof]] + mass * r * r / driven;
      lead.drive_rate[i] = inertia / kv;
    }
  }
  return lead;
}

Actuators::Actuators(const mjModel* m, const mjData* d, const ReplayIds& ids,
                     const WheelCommandMap& map, const ModelError* error)
    : nu_(m->nu) {
  if (!error) return;
  bias_ = error->steering_bias;
  gain_ = 1 + error->steering_gain_error;
  for (size_t i = 0; i < ids.steer_actuator.size(); ++i) {
    if (ids.steer_actuator[i] >= 0 && map.wheels()[i].body == 0) {
      tractor_steer_.push_back(ids.steer_actuator[i]);
    }
  }
  const int delay = static_cast<int>(std::lround(error->actuator_delay_s / m->opt.timestep));
  slots_ = delay + 1;
  line_.resize(static_cast<size_t>(slots_) * nu_);
  for (int k = 0; k < slots_; ++k) std::copy(d->ctrl, d->ctrl + nu_, line_.begin() + k * nu_);
}

void Actuators::Apply(const mjModel* m, mjData* d, int step) {
  for (int a : tractor_steer_) d->ctrl[a] = Clamp(m, a, gain_ * d->ctrl[a] + bias_);
  if (slots_ <= 1) return;
  std::copy(d->ctrl, d->ctrl + nu_, line_.begin() + (step % slots_) * nu_);
  const auto oldest = line_.begin() + ((step + 1) % slots_) * nu_;
  std::copy(oldest, oldest + nu_, d->ctrl);
}

CommandStage::CommandStage(const CommandReference& reference, const mjModel* m, const mjData* d,
                           const ReplayIds& ids, const ModelError* error)
    : ref_(reference),
      m_(m),
      ids_(&ids),
      tracking_(reference.lqr != nullptr),
      actuators_(m, d, ids, *reference.map, error),
      dt_(m->opt.timestep),
      noise_(error ? error->noise_seed : 0),
      wdata_(reference.map->CreateData()) {
  const TractorTrailerModel& model = ref_.map->model();
  const int n = model.num_states();
  steer_states_ = {TractorTrailerModel::kSteering};
  steer_inputs_ = {1};
  for (int k = 1; k <= model.num_trailers(); ++k) {
    if (model.trailer_steering_index(k) >= 0) {
      steer_states_.push_back(model.trailer_steering_index(k));
      steer_inputs_.push_back(model.trailer_steering_input(k));
    }
  }
  if (error) {
    position_noise_ = error->feedback_position_noise * ref_.meters_per_unit;
    heading_noise_ = error->feedback_heading_noise;
  }
  // tan phi = L tan delta / (L + b tan delta), the inverse of AckermannWheelAngles
  const double range = ids.steer_range[ids.front_left];
  const double L = ref_.tractor_wheelbase;
  phi_max_ = std::atan2(L * std::sin(range),
                        L * std::cos(range) + 0.5 * ref_.tractor_track * std::sin(range));
  phi_c_ = ref_.ref->states.col(0);
  x_fb_.resize(n);
  x_cmd_.resize(n);
  e_.resize(n);
  u_.resize(model.num_inputs());
  du_.resize(model.num_inputs());
}

void CommandStage::Apply(int step, int i_plan, int k, double t, const std::vector<double>& heading,
                         mjData* d) {
  const bool moving = i_plan >= 0 && i_plan < ref_.ref->num_steps();
  Inputs(moving, k, d, heading);
  ref_.map->Compute(x_cmd_, u_, &wdata_, &commands_);
  if (ref_.options->command_filter) ref_.options->command_filter(t, &commands_);
  WriteControls(moving, k, d);
  actuators_.Apply(m_, d, step);
  AdvanceSteering(moving, k);
}

void CommandStage::MeasuredState(const mjData* d, const std::vector<double>& heading) {
  const TractorTrailerModel& model = ref_.map->model();
  const int num_bodies = model.num_bodies();
  x_fb_[0] = d->site_xpos[3 * ids_->axle_sites[0]];
  x_fb_[1] = d->site_xpos[3 * ids_->axle_sites[0] + 1];
  for (int b = 0; b < num_bodies; ++b) x_fb_[model.heading_index(b)] = heading[b];
  if (position_noise_ > 0) {
    x_fb_[0] += noise_.Normal(0, position_noise_);
    x_fb_[1] += noise_.Normal(0, position_noise_);
  }
  if (heading_noise_ > 0) {
    for (int b = 0; b < num_bodies; ++b) {
      x_fb_[model.heading_index(b)] += noise_.Normal(0, heading_noise_);
    }
  }
  for (int si : steer_states_) x_fb_[si] = phi_c_[si];
}

void CommandStage::Inputs(bool moving, int k, const mjData* d, const std::vector<double>& heading) {
  const ReferenceTrajectory& ref = *ref_.ref;
  x_cmd_ = ref.states.col(k);
  u_.setZero();
  if (moving) {
    u_ = ref.inputs.col(k);
    if (tracking_) {
      x_fb_ = x_cmd_;
      MeasuredState(d, heading);
      ref_.lqr->Feedback(k, x_fb_, &e_, &du_);
      if (ref_.options->feedback_filter) ref_.options->feedback_filter(k, x_fb_, *ref_.lqr, &du_);
      u_ += du_;
    }
  }
  if (tracking_) {
    for (int si : steer_states_) x_cmd_[si] = phi_c_[si];
  }
}

void CommandStage::WriteControls(bool moving, int k, mjData* d) const {
  const ServoLead& lead = *ref_.lead;
  for (int i = 0; i < ref_.map->num_wheels(); ++i) {
    const int steer = ids_->steer_actuator[i], drive = ids_->drive_actuator[i];
    if (steer >= 0) {
      double ctrl = commands_.steer_angle[i];
      if (moving) {
        ctrl += lead.steer_rate[i] * (*ref_.steer_dot)(i, k) +
                lead.steer_accel[i] * (*ref_.steer_ddot)(i, k);
      }
      d->ctrl[steer] = Clamp(m_, steer, ctrl);
    }
    if (drive >= 0) {
      double ctrl = commands_.spin_rate[i];
      if (moving) ctrl += lead.drive_rate[i] * (*ref_.spin_dot)(i, k);
      d->ctrl[drive] = Clamp(m_, drive, ctrl);
    }
  }
}

void CommandStage::AdvanceSteering(bool moving, int k) {
  if (!moving) return;
  for (size_t j = 0; j < steer_states_.size(); ++j) {
    const int si = steer_states_[j];
    phi_c_[si] = tracking_ ? phi_c_[si] + dt_ * u_[steer_inputs_[j]] : ref_.ref->states(si, k + 1);
  }
  // no wind-up beyond what the front steering joints can do
  if (tracking_) {
    phi_c_[TractorTrailerModel::kSteering] =
        std::clamp(phi_c_[TractorTrailerModel::kSteering], -phi_max_, phi_max_);
  }
}

}  // namespace pathwarp
