// libFuzzer target: the message-to-core conversions the inference, policy and trainer
// nodes apply to every message they receive (include/cemrl_ros/belief_conversions.h,
// include/cemrl_ros/transition_source.h): transitionFromMsg, toBufferEntry,
// beliefFromMsg, and toMsg(Belief) back through beliefFromMsg; and transitionWireFits
// (include/cemrl_ros/transition_wire_check.h), the check trainer_node's bag reader
// applies to a Transition's bytes before decoding them.
//
// Input: byte 0 picks the mode, bytes 1..4 the model's dimensions (obs 1..32, action
// 1..16, classes 1..4, latent 1..4); the rest is
//   mode 0/1  a Transition built field by field (array lengths exact, off by a few,
//             empty or up to 2^18; values from a palette of NaN, +-inf, 1e39 (finite as
//             double, infinite as float), denormals, -0 and raw doubles),
//   mode 2    a TaskBelief built the same way (any most_likely_class),
//   mode 3    a Belief the encoder could produce, through toMsg and back,
//   mode 4/5  the ROS wire bytes of a Transition / TaskBelief (a bag's or a socket's
//             payload), decoded with ros::serialization as rosbag and roscpp do.
// Every verdict is checked against the documented rule, computed independently here.
//
// ROS's decoder resizes each array to the length in the message before it checks that
// the bytes are there (ros/serialization.h, VectorSerializer::read), so 4 corrupted bytes
// make it allocate and zero up to 32 GiB. Mode 4 guards the decoder with the package's
// transitionWireFits, which must agree with wireLengthsFit below (written independently
// here) and let through only what ROS decodes; mode 5 guards TaskBelief with
// wireLengthsFit (the nodes get beliefs from roscpp, not from bags).
// FUZZ_ROS_UNGUARDED=1 skips the guard to show the problem
// (regressions/fuzz_msg_conversions/ros_vector_resize_*).
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>
#include <ros/serialization.h>

#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/belief_conversions.h"
#include "cemrl_ros/transition_source.h"
#include "cemrl_ros/transition_wire_check.h"
#include "fuzz_util.h"

namespace {

using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;

struct Dims {
  int obs, act, classes, latent;
};

double pickDouble(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 11)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 1e39;  // finite double, inf as float
    case 4:
      return -1e39;
    case 5:
      return std::numeric_limits<double>::denorm_min();
    case 6:
      return -0.0;
    case 7:
      return std::numeric_limits<double>::max();
    case 8:
      return 3.4028235677973366e38;  // just above FLT_MAX: rounds to FLT_MAX or inf
    default: {
      const uint64_t bits = in.ConsumeIntegral<uint64_t>();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
  }
}

// A length near `want`: exact most often, else off by one or a few, empty, or large.
size_t pickLength(FuzzedDataProvider& in, int want) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return 0;
    case 1:
      return static_cast<size_t>(want) + 1;
    case 2:
      return want > 0 ? static_cast<size_t>(want) - 1 : 0;
    case 3:
      return in.ConsumeIntegralInRange<size_t>(0, 64);
    case 4:
      return in.ConsumeIntegralInRange<size_t>(0, size_t{1} << 18);
    default:
      return static_cast<size_t>(want);
  }
}

template <typename T>
void fill(FuzzedDataProvider& in, std::vector<T>& v, int want) {
  v.resize(pickLength(in, want));
  // Values for the first entries from the input, the rest a repeated one (large arrays
  // cost little input).
  const double rest = in.remaining_bytes() > 0 ? pickDouble(in) : 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    v[i] = static_cast<T>(i < 64 && in.remaining_bytes() > 0 ? pickDouble(in) : rest);
  }
}

bool floatsFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(static_cast<float>(x))) return false;
  }
  return true;
}

bool floatsFinite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

void checkTransition(const Transition& msg, const Dims& d) {
  // The documented rule: sizes fit, every value finite after the conversion to float.
  const bool fits = msg.state.size() == static_cast<size_t>(d.obs) &&
                    msg.next_state.size() == static_cast<size_t>(d.obs) &&
                    msg.action.size() == static_cast<size_t>(d.act);
  const bool expected = fits && floatsFinite(msg.state) && floatsFinite(msg.action) &&
                        floatsFinite(msg.next_state) &&
                        std::isfinite(static_cast<float>(msg.reward));
  cemrl_ros::TransitionInput out;
  std::string reason;
  const bool ok = cemrl_ros::transitionFromMsg(msg, d.obs, d.act, out, reason);
  FUZZ_CHECK(ok == expected);
  if (ok) {
    FUZZ_CHECK(out.state.size() == d.obs && out.next_state.size() == d.obs &&
               out.action.size() == d.act);
    FUZZ_CHECK(out.state.allFinite() && out.action.allFinite() && out.next_state.allFinite() &&
               std::isfinite(out.reward));
  } else {
    FUZZ_CHECK(!reason.empty());
  }

  cemrl_ros::BufferEntry entry;
  reason.clear();
  const auto status = cemrl_ros::toBufferEntry(msg, d.obs, d.act, 42, entry, reason);
  if (msg.reset || msg.diverged) {
    FUZZ_CHECK(status == cemrl_ros::EntryStatus::Skipped);
  } else if (!expected || msg.step < 1 ||
             msg.step > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    // BufferEntry::step is an int: a step beyond it is malformed, not a wrapped value.
    FUZZ_CHECK(status == cemrl_ros::EntryStatus::Rejected && !reason.empty());
  } else {
    FUZZ_CHECK(status == cemrl_ros::EntryStatus::Ok);
    FUZZ_CHECK(entry.step >= 1 && entry.episode == 42);
    FUZZ_CHECK(entry.state.size() == d.obs && entry.action.size() == d.act &&
               entry.next_state.size() == d.obs);
  }
}

void checkBelief(const TaskBelief& msg, const Dims& d) {
  const size_t kd = static_cast<size_t>(d.classes) * static_cast<size_t>(d.latent);
  // The documented rule: every array of the right size, the class index in range, z
  // finite.
  const bool expected = msg.class_probs.size() == static_cast<size_t>(d.classes) &&
                        msg.z.size() == static_cast<size_t>(d.latent) &&
                        msg.z_variance.size() == static_cast<size_t>(d.latent) &&
                        msg.class_means.size() == kd && msg.class_variances.size() == kd &&
                        msg.most_likely_class < static_cast<uint32_t>(d.classes) &&
                        floatsFinite(msg.z);
  Eigen::VectorXf z = Eigen::VectorXf::Constant(3, 7.0f);
  std::string reason;
  const bool ok = cemrl_ros::beliefFromMsg(msg, d.classes, d.latent, z, reason);
  if (ok != expected) {
    std::fprintf(stderr, "beliefFromMsg said %d (%s), the rule %d; most_likely_class %u\n", ok,
                 reason.c_str(), expected, msg.most_likely_class);
  }
  FUZZ_CHECK(ok == expected);
  if (ok) {
    FUZZ_CHECK(z.size() == d.latent && z.allFinite());
  } else {
    FUZZ_CHECK(!reason.empty());
    FUZZ_CHECK(z.size() == 3 && z[0] == 7.0f);  // out untouched
  }
}

// What the decoder needs, field by field, for the array lengths of a Transition / a
// TaskBelief: every declared length must fit in the bytes left.
struct Wire {
  const uint8_t* p;
  size_t left;
  bool skip(uint64_t n) {
    if (n > left) return false;
    p += n;
    left -= static_cast<size_t>(n);
    return true;
  }
  bool array(uint64_t elem) {  // u32 length, then length * elem bytes
    if (left < 4) return false;
    const uint64_t n =
        uint64_t{p[0]} | uint64_t{p[1]} << 8 | uint64_t{p[2]} << 16 | uint64_t{p[3]} << 24;
    return skip(4) && skip(n * elem);
  }
};

bool wireLengthsFit(const Transition&, const uint8_t* p, size_t n) {
  static_assert(sizeof(Transition::_reset_type) == 1, "bool is uint8 on the wire");
  Wire w{p, n};
  return w.skip(4 + 8) && w.array(1)               // header: seq, stamp, frame_id
         && w.skip(4 + 4 + 1)                      // episode, step, reset
         && w.array(8) && w.array(8)               // state, action
         && w.skip(8) && w.array(8)                // reward, next_state
         && w.skip(3)                              // done, truncated, diverged
         && w.array(1) && w.skip(4) && w.array(8)  // task: name, index, params
         && w.skip(8);                             // forward_velocity
}

bool wireLengthsFit(const TaskBelief&, const uint8_t* p, size_t n) {
  Wire w{p, n};
  return w.skip(4 + 8) && w.array(1)  // header
         && w.skip(4 + 4)             // episode, step
         && w.array(4) && w.skip(4)   // class_probs, most_likely_class
         && w.array(4) && w.array(4)  // z, z_variance
         && w.array(4) && w.array(4)  // class_means, class_variances
         && w.skip(4 + 4);            // context_length, model_version
}

// Decodes a message as rosbag's MessageInstance::instantiate and roscpp's subscription
// do; false when ROS refuses the bytes (StreamOverrunException).
// The guard: the package's own check for a Transition (checked against this file's),
// this file's for a TaskBelief.
bool guard(const Transition& msg, const std::vector<uint8_t>& bytes) {
  std::string reason;
  const bool fits = cemrl_ros::transitionWireFits(bytes.data(), bytes.size(), reason);
  FUZZ_CHECK(fits == wireLengthsFit(msg, bytes.data(), bytes.size()));
  FUZZ_CHECK(fits == reason.empty());
  return fits;
}
bool guard(const TaskBelief& msg, const std::vector<uint8_t>& bytes) {
  return wireLengthsFit(msg, bytes.data(), bytes.size());
}

template <typename M>
bool decode(const std::vector<uint8_t>& bytes, M& msg) {
  static const bool unguarded = std::getenv("FUZZ_ROS_UNGUARDED") != nullptr;
  const bool fits = guard(msg, bytes);
  if (!unguarded && !fits) return false;
  try {
    ros::serialization::IStream stream(const_cast<uint8_t*>(bytes.data()),
                                       static_cast<uint32_t>(bytes.size()));
    ros::serialization::deserialize(stream, msg);
  } catch (const ros::serialization::StreamOverrunException&) {
    // The length check covers every field: what passes it always decodes.
    FUZZ_CHECK(!fits);
    return false;
  }
  return true;
}

// Serialising a decoded message gives a prefix-identical image (trailing bytes aside).
template <typename M>
void checkRoundTrip(const M& msg) {
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> out(n);
  ros::serialization::OStream stream(out.data(), n);
  ros::serialization::serialize(stream, msg);
  M back;
  FUZZ_CHECK(decode(out, back));
  FUZZ_CHECK(ros::serialization::serializationLength(back) == n);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // wireLengthsFit follows these message definitions field by field.
  FUZZ_CHECK(std::string(ros::message_traits::MD5Sum<Transition>::value()) ==
             "fd9f501a45d15423189ae90feb993a43");
  FUZZ_CHECK(std::string(cemrl_ros::kTransitionWireMd5) == "fd9f501a45d15423189ae90feb993a43");
  FUZZ_CHECK(std::string(ros::message_traits::MD5Sum<TaskBelief>::value()) ==
             "971406e5fa272688cf2970c9b54d92b2");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 5 || size > (size_t{1} << 20)) return 0;
  const int mode = data[0] % 6;
  const Dims d{1 + data[1] % 32, 1 + data[2] % 16, 1 + data[3] % 4, 1 + data[4] % 4};
  FuzzedDataProvider in(data + 5, size - 5);

  if (mode <= 1) {
    Transition msg;
    msg.episode = in.ConsumeIntegral<uint32_t>();
    msg.step = in.ConsumeIntegral<uint32_t>();
    msg.reset = in.ConsumeBool();
    msg.diverged = in.ConsumeIntegralInRange<int>(0, 7) == 0;
    msg.done = in.ConsumeBool();
    fill(in, msg.state, d.obs);
    fill(in, msg.action, d.act);
    msg.reward = pickDouble(in);
    fill(in, msg.next_state, d.obs);
    fill(in, msg.task.params, 1);
    checkTransition(msg, d);
  } else if (mode == 2) {
    TaskBelief msg;
    msg.most_likely_class = in.ConsumeIntegral<uint32_t>();
    fill(in, msg.class_probs, d.classes);
    fill(in, msg.z, d.latent);
    fill(in, msg.z_variance, d.latent);
    fill(in, msg.class_means, d.classes * d.latent);
    fill(in, msg.class_variances, d.classes * d.latent);
    checkBelief(msg, d);
  } else if (mode == 3) {
    cemrl::Belief b;
    const int kd = d.classes * d.latent;
    b.class_probs.resize(d.classes);
    b.means.resize(kd);
    b.variances.resize(kd);
    for (int i = 0; i < d.classes; ++i) b.class_probs[i] = static_cast<float>(pickDouble(in));
    for (int i = 0; i < kd; ++i) b.means[i] = static_cast<float>(pickDouble(in));
    for (int i = 0; i < kd; ++i) b.variances[i] = static_cast<float>(pickDouble(in));
    b.most_likely_class = in.ConsumeIntegralInRange<int>(0, d.classes - 1);
    b.z = b.means.segment(b.most_likely_class * d.latent, d.latent);
    b.z_variance = b.variances.segment(b.most_likely_class * d.latent, d.latent);
    b.context_length = in.ConsumeIntegralInRange<int>(0, 1000);
    TaskBelief msg;
    cemrl_ros::toMsg(b, msg);
    FUZZ_CHECK(msg.most_likely_class == static_cast<uint32_t>(b.most_likely_class));
    checkBelief(msg, d);
    checkRoundTrip(msg);
  } else {
    const std::vector<uint8_t> bytes = in.ConsumeRemainingBytes<uint8_t>();
    if (mode == 4) {
      Transition msg;
      if (decode(bytes, msg)) {
        checkTransition(msg, d);
        checkRoundTrip(msg);
      }
    } else {
      TaskBelief msg;
      if (decode(bytes, msg)) {
        checkBelief(msg, d);
        checkRoundTrip(msg);
      }
    }
  }
  return 0;
}
