#include "gui/competence_designer_window.h"

#include <imgui.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "comms/error.h"
#include "gui/render/mesh.h"
#include "mannequin/body_mesh.h"
#include "mannequin/skeleton.h"

namespace gp::gui {

CompetenceDesignerWindow::CompetenceDesignerWindow(std::function<void(const std::string&)> layout,
                                                   std::function<void(const std::string&)> logged)
    : layout_(std::move(layout)), logged_(std::move(logged)) {}

template <class F>
void CompetenceDesignerWindow::act(const std::string& what, F&& f) {
  try {
    f();
    status_ = what;
    if (logged_) logged_(what);
  } catch (const Error& e) {
    status_ = std::string("error: ") + e.what();
    if (logged_) logged_(status_);
  }
}

namespace {
// In front of the mannequin (it faces +z), a little to its left and above, the whole body in view,
// and aimed about 0.9 m to its side so that it stands in the right half of the view, beside the
// designer's window.
render::Camera designerCamera() {
  render::Camera c;
  c.eye = glm::vec3(0.48f, 1.5f, 3.26f);
  c.target = glm::vec3(-0.72f, 0.85f, 0.56f);
  c.fovyDeg = 45.0f;
  return c;
}
}  // namespace

bool CompetenceDesignerWindow::isSphere(uint32_t id) const {
  return previewing() && id >= kPlaceholderPick && id <= kPlaceholderPick + d_.competence().contacts.size();
}

std::optional<glm::vec3> CompetenceDesignerWindow::spherePosition(uint32_t id) const {
  if (!isSphere(id)) return std::nullopt;
  if (id == kPlaceholderPick) return glm::vec3(placeholder_[0], placeholder_[1], placeholder_[2]);
  return d_.competence().contacts[id - kPlaceholderPick - 1].position;
}

void CompetenceDesignerWindow::dragSphere(uint32_t id, glm::vec3 p) {
  if (!isSphere(id)) return;
  ++viewRevision_;
  if (id == kPlaceholderPick) {
    placeholder_[0] = p.x, placeholder_[1] = p.y, placeholder_[2] = p.z;
    return;
  }
  const std::string name = d_.competence().contacts[id - kPlaceholderPick - 1].name;
  try {
    d_.moveContact(name, p);  // its points keep their effectors' offsets (the designer's API)
  } catch (const Error& e) {
    status_ = std::string("error: ") + e.what();
  }
}

void CompetenceDesignerWindow::dragSphereEnd(uint32_t id) {
  if (!isSphere(id)) return;
  const glm::vec3 p = *spherePosition(id);
  char what[160];
  if (id == kPlaceholderPick)
    std::snprintf(what, sizeof what, "moved the place-holder to %.3f %.3f %.3f", p.x, p.y, p.z);
  else
    std::snprintf(what, sizeof what, "moved contact %s to %.3f %.3f %.3f",
                  d_.competence().contacts[id - kPlaceholderPick - 1].name.c_str(), p.x, p.y, p.z);
  status_ = what;
  if (logged_) logged_(what);
}

std::optional<render::Camera> CompetenceDesignerWindow::takeCameraRequest() {
  if (!previewing()) cameraAsked_ = false;  // asked again when the preview shows again
  if (!previewing() || cameraAsked_) return std::nullopt;
  cameraAsked_ = true;
  return designerCamera();
}

std::string CompetenceDesignerWindow::takeTryRequest() { return std::exchange(tryFile_, std::string()); }

void CompetenceDesignerWindow::buildPreview(render::RenderScene& scene, render::CameraTargets& cameras) {
  if (!previewing()) return;
  const Skeleton skel = Skeleton::mannequin();
  if (body_.empty())
    for (BodyPart& part : buildBodyMesh(skel)) {
      const int joint = part.joint;
      body_.emplace_back(std::make_shared<render::Mesh>(render::MeshData{part.positions, part.normals, part.indices}, part.name),
                         joint);
      bodyColours_.push_back(part.colour);
    }
  if (!sphere_) sphere_ = render::makeSphere(1.0f);
  if (!adapter_ || !(adapterFor_ == d_.competence())) {
    adapter_ = std::make_unique<MotionAdapter>(d_.adapter());
    adapterFor_ = d_.competence();
  }
  Pose pose;
  adapter_->sample(time_, pose);
  const std::vector<RigidTransform> joints = forwardKinematics(skel, pose, adapter_->motionRoot());
  scene = render::RenderScene{};
  scene.background = glm::vec3(0.55f, 0.62f, 0.70f);
  for (size_t i = 0; i < body_.size(); ++i)
    scene.items.push_back(render::DrawItem{body_[i].first, joints[static_cast<size_t>(body_[i].second)].matrix(), bodyColours_[i], false, 0});
  auto ball = [&](glm::vec3 at, float r, glm::vec3 colour, uint32_t id) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), at) * glm::scale(glm::mat4(1.0f), glm::vec3(r));
    scene.items.push_back(render::DrawItem{sphere_, m, colour, false, id});
  };
  // The place-holder, blue as in Figure 5.7; the contacts already made, orange and a little larger,
  // so that a contact just made at the place-holder covers it and is the one a drag takes (the
  // place-holder shows again where it was once the contact is dragged away).
  ball(glm::vec3(placeholder_[0], placeholder_[1], placeholder_[2]), 0.04f, glm::vec3(0.15f, 0.35f, 0.95f), kPlaceholderPick);
  const auto& contacts = d_.competence().contacts;
  for (size_t i = 0; i < contacts.size(); ++i)
    ball(contacts[i].position, 0.05f, glm::vec3(0.95f, 0.55f, 0.1f), kPlaceholderPick + 1 + static_cast<uint32_t>(i));
  // The chosen end effector's point now: where a contact point added at this time would touch.
  const char* effectors[] = {"left_hand", "right_hand", "left_foot", "right_foot"};
  if (const auto e = effectorFromName(effectors[effector_]))
    render::addCross(scene.lines, adapter_->effector(*e, time_), 0.04f, glm::vec3(1.0f, 1.0f, 0.2f), render::Overlay::Contacts, true);
  const render::NamedCamera cam{"designer", designerCamera()};
  cameras = render::CameraTargets{};
  cameras.cameras.push_back(cam);
  scene.camera = cam.camera;
}

void CompetenceDesignerWindow::draw() {
  if (!open) return;
  ImGui::SetNextWindowSize(ImVec2(520, 560), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(20, 40), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Competence designer", &open)) {
    ImGui::End();
    return;
  }
  auto L = [&](const std::string& n) {
    if (layout_) layout_("designer." + n);
  };
  ImGui::InputText("motion (BVH)", motion_, sizeof motion_);
  L("motion");
  if (ImGui::Button("Load motion"))
    act(std::string("loaded ") + motion_, [&] {
      // As written in the file; read from the working folder, else from the repository's motions.
      std::error_code ec;
      const bool here = std::filesystem::exists(motion_, ec);
      d_.loadMotion(motion_, "", here ? std::string(motion_) : std::string(GEPPETTO_SOURCE_DIR) + "/" + motion_);
      adapter_.reset();
      ++viewRevision_;
    });
  L("load_motion");
  ImGui::SameLine();
  if (ImGui::Button("Open competence")) act(std::string("opened ") + file_, [&] {
      if (!*file_) throw Error("Open: type the competence file's name in the File box first");
      d_ = CompetenceDesigner::open(file_);
      adapter_.reset();
      ++viewRevision_;
    });
  L("open");
  ImGui::InputText("file", file_, sizeof file_);
  L("file");
  if (ImGui::Button("Save")) act(std::string("saved competence ") + file_, [&] {
      if (!*file_) throw Error("Save: type the competence file's name first");
      d_.save(file_);
      saved_ = file_;
    });
  L("save");
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  if (!d_.hasMotion()) {
    ImGui::TextDisabled("load a motion to start");
  } else {
    const Competence& c = d_.competence();
    const float len = static_cast<float>(d_.motionLength());
    ImGui::SliderFloat("time (s)", &time_, 0.0f, len, "%.2f");
    L("time");
    time_ = std::clamp(time_, 0.0f, len);
    if (ImGui::Checkbox("Show in the main view", &showInView_)) ++viewRevision_;
    L("show_in_view");
    ImGui::SameLine();
    if (ImGui::Button("Try on an object"))
      act("try: click an object in the scene", [&] {
        // The scene's invocation names a file: the one in the File box, else a scratch file.
        const std::string path = *file_ ? std::string(file_)
                                        : (std::filesystem::temp_directory_path() / "geppetto-try-competence.json").string();
        d_.save(path);
        tryFile_ = path;
        showInView_ = false;  // the scene comes back into the view, to click on
        ++viewRevision_;
      });
    L("try");
    ImGui::Separator();
    ImGui::TextUnformatted("Periods");
    ImGui::InputText("period name", period_, sizeof period_);
    L("period_name");
    if (ImGui::Button("Add period at this time"))
      act(std::string("period ") + period_, [&] { d_.addPeriod(period_, time_); });
    L("add_period");
    for (const Period& p : c.periods) {
      ImGui::BulletText("%s from %.2f s", p.name.c_str(), p.start);
      ImGui::SameLine();
      ImGui::PushID(p.name.c_str());
      if (ImGui::SmallButton("remove")) {
        const std::string n = p.name;
        act("removed period " + n, [&] { d_.removePeriod(n); });
        ImGui::PopID();
        break;
      }
      ImGui::PopID();
    }
    ImGui::Separator();
    ImGui::TextUnformatted("Contacts");
    ImGui::InputText("contact name", contact_, sizeof contact_);
    L("contact_name");
    ImGui::DragFloat3("place-holder (m)", placeholder_, 0.01f);
    L("placeholder");
    if (ImGui::Button("Add contact at the place-holder"))
      act(std::string("contact ") + contact_, [&] {
        d_.addContact(contact_, glm::vec3(placeholder_[0], placeholder_[1], placeholder_[2]));
        ++viewRevision_;
      });
    L("add_contact");
    const char* effectors[] = {"left_hand", "right_hand", "left_foot", "right_foot"};
    ImGui::Combo("end effector", &effector_, effectors, 4);
    L("effector");
    if (ImGui::Button("Add contact point at this time")) {
      const auto e = effectorFromName(effectors[effector_]);
      act(std::string("contact point ") + effectors[effector_] + " on " + contact_,
          [&] { d_.addContactPoint(contact_, e.value_or(EndEffector::LeftHand), time_); });
    }
    L("add_point");
    for (const ContactArg& a : c.contacts) {
      ImGui::BulletText("%s at (%.2f, %.2f, %.2f)%s", a.name.c_str(), a.position.x, a.position.y, a.position.z,
                        a.secondary() ? ", secondary" : "");
      for (const ContactPoint& p : a.points)
        ImGui::Text("      %s at %.2f s", effectorName(p.effector), p.time);
    }
    if (!c.periods.empty()) {
      ImGui::Separator();
    ImGui::TextUnformatted("Parameters per period");
      paramPeriod_ = std::clamp(paramPeriod_, 0, static_cast<int>(c.periods.size()) - 1);
      if (ImGui::BeginCombo("period", c.periods[static_cast<size_t>(paramPeriod_)].name.c_str())) {
        for (size_t i = 0; i < c.periods.size(); ++i)
          if (ImGui::Selectable(c.periods[i].name.c_str(), static_cast<int>(i) == paramPeriod_)) paramPeriod_ = static_cast<int>(i);
        ImGui::EndCombo();
      }
      const std::string period = c.periods[static_cast<size_t>(paramPeriod_)].name;
      // One row per parameter, and per contact for the per-contact ones (EyeAction's looks and
      // monitoring, HandleAction's hold), in the designer's contact order.
      std::vector<std::pair<const CompetenceParamSpec*, std::string>> rows;
      for (const CompetenceParamSpec& s : competenceParams()) {
        if (!s.perContact) rows.emplace_back(&s, "");
        else
          for (const ContactArg& a : c.contacts) rows.emplace_back(&s, a.name);
      }
      for (const auto& row : rows) {
        const CompetenceParamSpec& s = *row.first;
        const std::string& contact = row.second;  // a plain reference: lambdas below capture it
        const std::string label = contact.empty() ? std::string(s.name) : std::string(s.name) + " (" + contact + ")";
        ImGui::PushID(label.c_str());
        ParamConstraint k = c.constraint(paramPeriod_, s.name, contact);
        float v = static_cast<float>(k.fixed ? *k.fixed : k.standard ? *k.standard : s.def);
        ImGui::SetNextItemWidth(160);
        const bool moved = ImGui::SliderFloat(label.c_str(), &v, static_cast<float>(s.min), static_cast<float>(s.max), "%.2f");
        L(std::string("param.") + s.name + (contact.empty() ? "" : "." + contact));
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.doc);
        if (moved) {
          ParamConstraint n = k;
          if (n.fixed) n.fixed = v;
          else n.standard = v;
          if (n.min && *n.min > v) n.min = v;
          if (n.max && *n.max < v) n.max = v;
          act("", [&] { d_.setParam(period, s.name, n, contact); });
        }
        ImGui::SameLine();
        auto mark = [&](const char* what, std::optional<double> ParamConstraint::*field) {
          if (ImGui::SmallButton(what)) {
            ParamConstraint n = k;
            if (field == &ParamConstraint::fixed) n = ParamConstraint{}, n.fixed = v;
            else n.fixed.reset(), n.*field = v;
            act(label + " " + what + " in " + period, [&] { d_.setParam(period, s.name, n, contact); });
          }
          ImGui::SameLine();
        };
        mark("min", &ParamConstraint::min);
        mark("max", &ParamConstraint::max);
        mark("std", &ParamConstraint::standard);
        mark("fixed", &ParamConstraint::fixed);
        ImGui::NewLine();
        ImGui::PopID();
      }
    }
  }
  ImGui::End();
}

}  // namespace gp::gui
