// geograsp_node: grasps from a camera's sensor_msgs/PointCloud2 topic (ROS 1).
//   in:  cloud_in (sensor_msgs/PointCloud2)
//   out: ~grasps (geometry_msgs/PoseArray: one palm pose per object, in pick order),
//        ~markers (visualization_msgs/MarkerArray), ~result (std_msgs/String: the
//        CLI's geograsp/1 document), ~labels (sensor_msgs/PointCloud2 with a label field)
//   parameters: ~config (JSON file), ~hand, ~arm, ~set (list of key=value),
//        ~target_frame, ~camera_frame (for clouds already in a z-up frame), ~tf_timeout_s
// Message conversion and publishing only: the work is grasp_worker.cpp's.
#include <geometry_msgs/PoseArray.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>
#include <cstring>
#include <sstream>

#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/json.hpp"
#include "grasp_worker.hpp"

namespace {

using geograsp_ros::CloudJob;
using geograsp_ros::CloudOutcome;

// ~config, then ~hand, ~arm, then each of ~set: the CLI's -c, --hand, --arm, --set.
geograsp::Settings settings_from(const ros::NodeHandle& pnh) {
  geograsp::Settings s;
  // With ~camera_frame, a z-up cloud's camera pose comes from TF, cloud by cloud
  // (checked then): the configuration need not hold one. A stand-in pose lets it
  // pass the checks of each step, and is taken out after.
  std::string camera_frame;
  geograsp::Mat4 stand_in = geograsp::kIdentity4;
  stand_in[3] = 1e3;
  if (pnh.getParam("camera_frame", camera_frame) && !camera_frame.empty()) s.input.T_zup_camera = stand_in;
  std::string config, hand, arm;
  if (pnh.getParam("config", config) && !config.empty()) geograsp::apply_config_file(s, config);
  if (pnh.getParam("hand", hand) && !hand.empty()) geograsp::apply_hand(s, hand, "~hand");
  if (pnh.getParam("arm", arm) && !arm.empty()) geograsp::apply_override(s, "arm.model=" + arm, "~arm");
  std::vector<std::string> sets;
  std::string one;
  // A list (rosparam, a launch file), or one string: "a=1 b=2" or "[a=1, b=2]" (_set:=... on the command line).
  if (!pnh.getParam("set", sets) && pnh.getParam("set", one)) {
    for (char& c : one)
      if (c == '[' || c == ']' || c == ',') c = ' ';
    std::istringstream words(one);
    for (std::string w; words >> w;) sets.push_back(w);
  }
  for (const std::string& kv : sets) geograsp::apply_override(s, kv, "~set");
  if (s.input.T_zup_camera == stand_in)
    s.input.T_zup_camera = geograsp::kIdentity4;
  else
    geograsp::validate(s);
  return s;
}

geograsp::PointCloud2Message layout_of(const sensor_msgs::PointCloud2& m) {
  geograsp::PointCloud2Message out;
  out.frame_id = m.header.frame_id;
  out.stamp_sec = m.header.stamp.sec, out.stamp_nsec = m.header.stamp.nsec;
  out.height = m.height, out.width = m.width;
  for (const sensor_msgs::PointField& f : m.fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
  out.is_bigendian = m.is_bigendian != 0;
  out.point_step = m.point_step, out.row_step = m.row_step;
  out.data = m.data.data(), out.data_size = m.data.size();
  return out;
}

geometry_msgs::Pose pose_of(const Eigen::Isometry3d& T) {
  geometry_msgs::Pose p;
  p.position.x = T.translation().x(), p.position.y = T.translation().y(), p.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  p.orientation.x = q.x(), p.orientation.y = q.y(), p.orientation.z = q.z(), p.orientation.w = q.w();
  return p;
}

geometry_msgs::Point point_of(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x(), p.y = v.y(), p.z = v.z();
  return p;
}

class Node {
 public:
  Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, geograsp::Settings settings)
      : settings_(std::move(settings)), listener_(tf_) {
    pnh.param<std::string>("target_frame", target_frame_, "");
    pnh.param<std::string>("camera_frame", camera_frame_, "");
    pnh.param<double>("tf_timeout_s", tf_timeout_s_, 0.5);
    grasps_ = pnh.advertise<geometry_msgs::PoseArray>("grasps", 1);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
    result_ = pnh.advertise<std_msgs::String>("result", 1);
    labels_ = pnh.advertise<sensor_msgs::PointCloud2>("labels", 1);
    worker_ = std::make_unique<geograsp_ros::GraspWorker>([this](const CloudJob& j) { return prepare(j); },
                                                          [this](const CloudJob& j, const CloudOutcome& o) {
                                                            publish(j, o);
                                                          });
    cloud_in_ = nh.subscribe<sensor_msgs::PointCloud2>("cloud_in", 1, &Node::on_cloud, this);
    ROS_INFO("geograsp_node: listening on %s%s", cloud_in_.getTopic().c_str(),
             target_frame_.empty() ? "" : (", poses in " + target_frame_).c_str());
  }

 private:
  void on_cloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    CloudJob job;
    job.owner = std::shared_ptr<const void>(msg.get(), [msg](const void*) {});  // read in place, on the worker thread
    job.message = layout_of(*msg);
    job.topic = cloud_in_.getTopic();
    job.received = std::chrono::steady_clock::now();
    if (worker_->submit(std::move(job)))
      ROS_WARN_THROTTLE(5.0, "geograsp_node: a cloud arrived while one waited: %llu dropped so far (the newest wins)",
                        static_cast<unsigned long long>(worker_->dropped()));
  }

  Eigen::Isometry3d lookup(const std::string& to, const std::string& from, const ros::Time& stamp) {
    try {
      const geometry_msgs::TransformStamped t = tf_.lookupTransform(to, from, stamp, ros::Duration(tf_timeout_s_));
      const auto& r = t.transform.rotation;
      const auto& p = t.transform.translation;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
      T.translation() = Eigen::Vector3d(p.x, p.y, p.z);
      return T;
    } catch (const tf2::TransformException& e) {
      throw geograsp::InputError(cloud_in_.getTopic(), "no transform from " + from + " to " + to + ": " + e.what());
    }
  }

  // TF at the cloud's stamp: the z-up camera pose (input.frame = zup with ~camera_frame), the target frame.
  geograsp_ros::Prepared prepare(const CloudJob& job) {
    geograsp_ros::Prepared p;
    p.settings = settings_;
    const ros::Time stamp(job.message.stamp_sec, job.message.stamp_nsec);
    const std::string& cloud_frame = job.message.frame_id;
    if (!camera_frame_.empty() && settings_.input.frame == "zup") {
      p.settings.input.T_zup_camera = geograsp::to_mat4(lookup(cloud_frame, camera_frame_, stamp));
      geograsp::validate(p.settings);
    }
    p.target_frame = target_frame_.empty() ? cloud_frame : target_frame_;
    if (!target_frame_.empty() && target_frame_ != cloud_frame) p.T_target_cloud = lookup(target_frame_, cloud_frame, stamp);
    return p;
  }

  void publish(const CloudJob& job, const CloudOutcome& o) {
    try {
      std_msgs::String text;
      text.data = geograsp::json_text(o.document);
      result_.publish(text);
      std_msgs::Header header;
      header.stamp = ros::Time(job.message.stamp_sec, job.message.stamp_nsec);
      header.frame_id = o.prepared.target_frame;
      geometry_msgs::PoseArray poses;
      poses.header = header;
      visualization_msgs::MarkerArray markers;
      visualization_msgs::Marker clear;
      clear.action = visualization_msgs::Marker::DELETEALL;
      markers.markers.push_back(clear);
      if (!o.result) {
        ROS_ERROR("geograsp_node: %s", o.error.c_str());
      } else {
        // camera coordinates -> the target frame
        const Eigen::Isometry3d T_target_camera = o.prepared.T_target_cloud * o.frame.T_camera_cloud.inverse();
        for (int id : o.result->pick_order)
          for (const geograsp::ObjectResult& obj : o.result->objects)
            if (obj.id == id && !obj.grasps.empty() && obj.grasps.front().hand)
              poses.poses.push_back(pose_of(T_target_camera * obj.grasps.front().hand->T_camera_palm));
        for (const geograsp::ObjectResult& obj : o.result->objects) add_markers(obj, header, T_target_camera, markers);
        if (labels_.getNumSubscribers() > 0) labels_.publish(labels_of(job, o));
        const double in_node_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - job.received).count();
        ROS_DEBUG("geograsp_node: %zu objects, %zu poses; compute_grasps %.1f ms, receipt to ~result %.1f ms",
                  o.result->objects.size(), poses.poses.size(), o.compute_ms, in_node_ms);
      }
      grasps_.publish(poses);
      markers_.publish(markers);
    } catch (const std::exception& e) {
      ROS_ERROR("geograsp_node: publishing failed: %s", e.what());
    }
  }

  static void add_markers(const geograsp::ObjectResult& obj, const std_msgs::Header& header,
                          const Eigen::Isometry3d& T, visualization_msgs::MarkerArray& out) {
    const bool ok = obj.status == geograsp::ObjectStatus::ok;
    visualization_msgs::Marker box;
    box.header = header;
    box.ns = "objects", box.id = obj.id, box.type = visualization_msgs::Marker::CUBE;
    Eigen::Isometry3d T_box = Eigen::Isometry3d::Identity();
    T_box.linear() = obj.axis.box.axes.cast<double>();
    T_box.translation() = obj.axis.box.center.cast<double>();
    box.pose = pose_of(T * T_box);
    box.scale.x = std::max(1e-3f, obj.axis.box.size_m.x());
    box.scale.y = std::max(1e-3f, obj.axis.box.size_m.y());
    box.scale.z = std::max(1e-3f, obj.axis.box.size_m.z());
    box.color.r = ok ? 0.2f : 0.9f, box.color.g = ok ? 0.8f : 0.3f, box.color.b = 0.2f, box.color.a = 0.3f;
    out.markers.push_back(box);

    visualization_msgs::Marker label = box;
    label.ns = "labels", label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.scale.x = label.scale.y = 0, label.scale.z = 0.02;
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0f;
    label.text = "object " + std::to_string(obj.id) + ": " + geograsp::to_string(obj.status);
    out.markers.push_back(label);

    if (obj.grasps.empty()) return;
    const geograsp::Grasp& g = obj.grasps.front();
    visualization_msgs::Marker contacts;
    contacts.header = header;
    contacts.ns = "contacts", contacts.id = obj.id, contacts.type = visualization_msgs::Marker::SPHERE_LIST;
    contacts.pose.orientation.w = 1;
    contacts.scale.x = contacts.scale.y = contacts.scale.z = 0.01;
    contacts.color.r = 1, contacts.color.g = 0.1f, contacts.color.b = 0.1f, contacts.color.a = 1;
    for (const geograsp::Vec3& c : g.contacts) contacts.points.push_back(point_of(T * c.cast<double>()));
    out.markers.push_back(contacts);
    visualization_msgs::Marker line = contacts;
    line.ns = "grasp_lines", line.type = visualization_msgs::Marker::LINE_LIST;
    line.scale.x = 0.003, line.scale.y = line.scale.z = 0;
    line.color.r = 1, line.color.g = 0.8f, line.color.b = 0.1f;
    out.markers.push_back(line);
  }

  // x, y, z (the cloud's own coordinates) and label per point, on the cloud's grid: --labels-out's cloud.
  static sensor_msgs::PointCloud2 labels_of(const CloudJob& job, const CloudOutcome& o) {
    sensor_msgs::PointCloud2 out;
    out.header.frame_id = job.message.frame_id;
    out.header.stamp = ros::Time(job.message.stamp_sec, job.message.stamp_nsec);
    out.height = job.message.height, out.width = job.message.width;
    const char* names[4] = {"x", "y", "z", "label"};
    for (std::uint32_t i = 0; i < 4; ++i) {
      sensor_msgs::PointField f;
      f.name = names[i], f.offset = 4 * i, f.count = 1;
      f.datatype = i < 3 ? sensor_msgs::PointField::FLOAT32 : sensor_msgs::PointField::UINT32;
      out.fields.push_back(f);
    }
    out.is_bigendian = false;
    out.point_step = 16, out.row_step = 16 * out.width;
    out.is_dense = false;
    const geograsp::PointsView& v = o.points->view;
    out.data.resize(std::size_t(16) * v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const geograsp::Vec3 p = v[i];
      const std::uint32_t label = i < o.result->labels.size() ? o.result->labels[i] : 0;
      std::memcpy(&out.data[16 * i], p.data(), 12);
      std::memcpy(&out.data[16 * i + 12], &label, 4);
    }
    return out;
  }

  geograsp::Settings settings_;
  std::string target_frame_, camera_frame_;
  double tf_timeout_s_ = 0.5;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher grasps_, markers_, result_, labels_;
  ros::Subscriber cloud_in_;
  std::unique_ptr<geograsp_ros::GraspWorker> worker_;
};

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rosconsole writes here: line by line, also into a file
  ros::init(argc, argv, "geograsp_node");
  ros::NodeHandle nh, pnh("~");
  geograsp::Settings settings;
  try {
    settings = settings_from(pnh);
  } catch (const geograsp::Error& e) {
    ROS_FATAL("geograsp_node: %s", e.what());
    return 1;
  }
  Node node(nh, pnh, std::move(settings));
  ros::spin();
  return 0;
}
