#include "model_edits.hpp"

#include <algorithm>
#include <stdexcept>

#include "mj_convert.hpp"

namespace scooter::twin {

ModelEdits::ModelEdits(const mjModel* scene) : scene_(scene) {
  model_ = mj_copyModel(nullptr, scene_);
  if (!model_) throw std::runtime_error("[twin::World] MuJoCo could not copy the model");
}

ModelEdits::~ModelEdits() {
  if (model_) mj_deleteModel(model_);
}

void ModelEdits::setContacts(int geom, bool on) {
  model_->geom_contype[geom] = on ? scene_->geom_contype[geom] : 0;
  model_->geom_conaffinity[geom] = on ? scene_->geom_conaffinity[geom] : 0;
}

void ModelEdits::setCondim(int geom, int condim) { model_->geom_condim[geom] = condim; }

void ModelEdits::activateWeld(int weld, const Eigen::Isometry3d& X_12) {
  // The weld's data (MuJoCo 2.2): [0, 3) the anchor in body2's frame (its origin), [3, 6) that
  // point in body1's frame, [6, 10) body2's orientation in body1's, [10] the torque scale.
  mjtNum* d = model_->eq_data + mjNEQDATA * weld;
  mj::fromVec(Eigen::Vector3d::Zero(), d);
  mj::fromVec(X_12.translation(), d + 3);
  mj::fromQuat(Eigen::Quaterniond(X_12.linear()).normalized(), d + 6);
  d[10] = 1;
  model_->eq_active[weld] = 1;
}

void ModelEdits::deactivateWeld(int weld) { model_->eq_active[weld] = 0; }

void ModelEdits::copyFrom(const ModelEdits& other) {
  const int ngeom = model_->ngeom;
  std::copy_n(other.model_->geom_contype, ngeom, model_->geom_contype);
  std::copy_n(other.model_->geom_conaffinity, ngeom, model_->geom_conaffinity);
  std::copy_n(other.model_->eq_active, model_->neq, model_->eq_active);
  std::copy_n(other.model_->eq_data, mjNEQDATA * model_->neq, model_->eq_data);
  std::copy_n(other.model_->geom_condim, ngeom, model_->geom_condim);
}

}  // namespace scooter::twin
