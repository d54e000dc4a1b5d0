#include "cemrl_ros/model_reloader.h"

#include <exception>
#include <utility>

namespace cemrl_ros {

namespace {
// ros.cemrl_ros.reload, for the reloaders of inference and policy alike (the text names
// the node): a call site's logger is fixed at its first use.
constexpr const char* kLog = "reload";
}  // namespace

ModelReloader::ModelReloader(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                             std::string who, Install install)
    : nh_(nh), pnh_(pnh), who_(std::move(who)), install_(std::move(install)) {}

ModelReloader::~ModelReloader() {
  // The thread first: a load in progress finishes before the node it installs into goes.
  if (spinner_) spinner_->stop();
  checkpoint_sub_.shutdown();
  load_srv_.shutdown();
}

void ModelReloader::start() {
  const std::string path = pnh_.param<std::string>("checkpoint", "");
  if (path.empty()) {
    ROS_INFO_NAMED(kLog,
                   "%s: no ~checkpoint given: waiting for one on the checkpoint topic or the "
                   "load_checkpoint service",
                   who_.c_str());
  } else {
    std::string message;
    load(path, message);  // a refusal is logged there; the node waits for another one
  }
  ros::NodeHandle qnh(nh_), qpnh(pnh_);
  qnh.setCallbackQueue(&queue_);
  qpnh.setCallbackQueue(&queue_);
  checkpoint_sub_ = qnh.subscribe("checkpoint", 5, &ModelReloader::onCheckpoint, this);
  load_srv_ = qpnh.advertiseService("load_checkpoint", &ModelReloader::onLoad, this);
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

ModelReloader::Dims ModelReloader::dimsOf(const cemrl::CemrlModel& model) {
  const cemrl::CemrlConfig& c = model.config();
  return {static_cast<int>(c.sac.obs_dim), static_cast<int>(c.sac.action_dim),
          c.encoder.num_classes, c.encoder.latent_dim};
}

std::string ModelReloader::describe(const Dims& d) {
  return "observation " + std::to_string(d.obs) + ", action " + std::to_string(d.action) + ", K " +
         std::to_string(d.classes) + ", D " + std::to_string(d.latent);
}

bool ModelReloader::load(const std::string& path, std::string& message) {
  std::lock_guard<std::mutex> serial(load_mutex_);
  const ros::WallTime start = ros::WallTime::now();
  auto refuse = [&](const std::string& reason) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++refused_;
    last_refusal_ = reason;
    message = "refused: " + reason;
    const std::string keeping =
        have_model_ ? "keeping version " + std::to_string(version_) : "still no model";
    ROS_ERROR_NAMED(kLog, "%s: refused %s; %s (%lu refused so far)", who_.c_str(), reason.c_str(),
                    keeping.c_str(), static_cast<unsigned long>(refused_));
    return false;
  };
  if (path.empty()) return refuse("an empty checkpoint path");
  ROS_DEBUG_NAMED(kLog, "%s: reading checkpoint '%s'", who_.c_str(), path.c_str());

  std::unique_ptr<cemrl::CemrlModel> model;
  try {
    // Checks magic, length (truncation), CRC (corruption), every tensor's shape against
    // the stored config; throws naming the file.
    model = cemrl::CemrlModel::load(path);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    // The core names the file in most of its messages; make sure it is always there.
    return refuse(what.find(path) == std::string::npos ? "checkpoint '" + path + "': " + what
                                                       : what);
  }
  const Dims dims = dimsOf(*model);
  // dims_ is written only here, under load_mutex_: no other lock needed to read it.
  if (dims_ && !(*dims_ == dims)) {
    return refuse("checkpoint '" + path + "': other dimensions (" + describe(dims) +
                  ") than this node runs (" + describe(*dims_) +
                  "); restart the node to change them");
  }
  const uint32_t version = model->version;
  const cemrl::EncoderConfig encoder = model->config().encoder;
  try {
    install_(std::move(model), path);
  } catch (const std::exception& e) {
    return refuse("checkpoint '" + path + "': " + e.what());
  }
  const double seconds = (ros::WallTime::now() - start).toSec();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    dims_ = dims;
    have_model_ = true;
    version_ = version;
    path_ = path;
    ++loaded_;
    last_load_seconds_ = seconds;
  }
  message = "loaded version " + std::to_string(version);
  ROS_INFO_NAMED(kLog, "%s: loaded checkpoint '%s': version %u, K %d, D %d, T %d, in %.3f s",
                 who_.c_str(), path.c_str(), version, encoder.num_classes, encoder.latent_dim,
                 encoder.context_length, seconds);
  return true;
}

void ModelReloader::onCheckpoint(const CheckpointInfo::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    // The latched topic repeats itself on every reconnection: nothing new then.
    if (have_model_ && msg->path == path_ && msg->version == version_) {
      ROS_DEBUG_NAMED(kLog, "%s: checkpoint version %u announced again (latched): already loaded",
                      who_.c_str(), msg->version);
      return;
    }
  }
  ROS_INFO_NAMED(kLog, "%s: checkpoint version %u announced: %s", who_.c_str(), msg->version,
                 msg->path.c_str());
  std::string message;
  if (load(msg->path, message) && version() != msg->version) {
    ROS_WARN_NAMED(kLog, "%s: '%s' holds version %u, announced as %u (using the file's)",
                   who_.c_str(), msg->path.c_str(), version(), msg->version);
  }
}

bool ModelReloader::onLoad(LoadCheckpoint::Request& req, LoadCheckpoint::Response& res) {
  res.success = load(req.path, res.message);
  res.version = version();
  return true;
}

bool ModelReloader::haveModel() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return have_model_;
}

uint32_t ModelReloader::version() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return version_;
}

void ModelReloader::addDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat) const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  stat.add("checkpoint", have_model_ ? path_ : std::string("(none loaded)"));
  stat.add("model version", version_);
  stat.add("checkpoints loaded", loaded_);
  stat.add("checkpoints refused", refused_);
  stat.add("last refusal", last_refusal_.empty() ? std::string("(none)") : last_refusal_);
  stat.add("last load time (s)", last_load_seconds_);
}

}  // namespace cemrl_ros
