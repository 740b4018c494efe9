#include "gui/invoke_dialog.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "comms/error.h"

namespace gp::gui {

InvokeDialog::InvokeDialog(Document& doc, std::function<void(const std::string&)> layout,
                           std::function<void(const std::string&)> logged, std::function<std::unique_lock<std::mutex>()> lock)
    : doc_(doc), layout_(std::move(layout)), logged_(std::move(logged)), lock_(std::move(lock)) {}

template <class F>
void InvokeDialog::act(F&& f) {
  try {
    std::string what = f();
    status_ = what;
    if (logged_) logged_(what);
  } catch (const Error& e) {
    status_ = std::string("error: ") + e.what();
    if (logged_) logged_(status_);
  }
}

void InvokeDialog::show(const std::string& actor, const std::string& file) {
  comp_ = loadCompetence(resolveAssetPath(doc_.scene(), file));
  actor_ = actor;
  file_ = file;
  contacts_.clear();
  pending_.clear();
  invocation_ = -1;
  status_.clear();
  // The first contact takes the first object; the others keep their original positions (5.8a's
  // coordinates start at the place-holder's, which is where the designer put the contact).
  for (size_t i = 0; i < comp_.contacts.size(); ++i) {
    ContactChoice c;
    c.kind = i == 0 ? 0 : 2;
    for (int k = 0; k < 3; ++k) c.position[k] = comp_.contacts[i].position[k];
    contacts_[comp_.contacts[i].name] = c;
  }
  open = true;
}

InvokeDialog::Range InvokeDialog::rangeOf(const Competence& c, int period, const CompetenceParamSpec& spec,
                                          const std::string& contact) {
  const ParamConstraint k = c.constraint(period, spec.name, contact);
  Range r;
  r.lo = k.min.value_or(spec.min);
  r.hi = k.max.value_or(spec.max);
  r.start = k.startValue(spec.def);
  r.fixed = k.fixed.has_value();
  if (r.fixed) r.lo = r.hi = *k.fixed;
  return r;
}

void InvokeDialog::draw(int frame) {
  if (!open) return;
  ImGui::SetNextWindowSize(ImVec2(500, 600), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 520, 40), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Invoke competence", &open)) {
    ImGui::End();
    return;
  }
  ImGui::TextColored(ImVec4(0.5f, 0.9f, 1, 1), "%s", actor_.c_str());
  ImGui::SameLine();
  ImGui::Text("invokes %s", comp_.name.empty() ? file_.c_str() : comp_.name.c_str());
  ImGui::TextDisabled("%s", file_.c_str());
  contactsSection(frame);
  paramsSection();
  if (!status_.empty()) {
    ImGui::Separator();
    ImGui::TextWrapped("%s", status_.c_str());
  }
  ImGui::End();
}

void InvokeDialog::contactsSection(int frame) {
  auto L = [&](const std::string& n) {
    if (layout_) layout_("invoke." + n);
  };
  ImGui::Separator();
  ImGui::TextUnformatted("Contacts");
  // Objects and actors a contact can take (the description's: its ids do not change while frames compute).
  std::vector<std::string> ids;
  for (const ObjectDesc& o : doc_.scene().objects) ids.push_back(o.id);
  for (const ActorDesc& a : doc_.scene().actors)
    if (a.id != actor_) ids.push_back(a.id);
  for (const ContactArg& a : comp_.contacts) {
    ContactChoice& c = contacts_[a.name];
    ImGui::PushID(a.name.c_str());
    ImGui::BulletText("%s%s", a.name.c_str(), a.secondary() ? " (secondary)" : "");
    ImGui::RadioButton("object", &c.kind, 0);
    L("contact." + a.name + ".object");
    ImGui::SameLine();
    ImGui::RadioButton("position", &c.kind, 1);
    L("contact." + a.name + ".position");
    ImGui::SameLine();
    ImGui::RadioButton("original", &c.kind, 2);
    L("contact." + a.name + ".original");
    ImGui::Indent();
    if (c.kind == 0) {
      if (ids.empty()) {
        ImGui::TextDisabled("the scene has no object");
      } else {
        c.object = std::clamp(c.object, 0, static_cast<int>(ids.size()) - 1);
        ImGui::SetNextItemWidth(200);
        if (ImGui::BeginCombo("##obj", ids[static_cast<size_t>(c.object)].c_str())) {
          for (size_t i = 0; i < ids.size(); ++i)
            if (ImGui::Selectable(ids[i].c_str(), static_cast<int>(i) == c.object)) c.object = static_cast<int>(i);
          ImGui::EndCombo();
        }
        L("contact." + a.name + ".objects");
      }
    } else if (c.kind == 1) {
      // Three fields (x, y, z, m, world), each its own widget so each can be clicked and typed.
      const char* axes[] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        if (k) ImGui::SameLine();
        ImGui::SetNextItemWidth(70);
        ImGui::InputFloat(axes[k], &c.position[k], 0, 0, "%.2f");
        L("contact." + a.name + "." + axes[k]);
      }
      ImGui::SameLine();
      ImGui::TextDisabled("m");
    } else {
      ImGui::TextDisabled("where it was in the motion");
    }
    ImGui::Unindent();
    ImGui::PopID();
    if (c.kind == 0 && !ids.empty()) c.object = std::clamp(c.object, 0, static_cast<int>(ids.size()) - 1);
  }
  char label[96];
  std::snprintf(label, sizeof label, "Invoke at frame %d (%.2f s)", frame, frame / doc_.scene().fps);
  if (ImGui::Button(label)) {
    CompetenceInvocationDesc inv;
    inv.time = frame / doc_.scene().fps;
    inv.file = file_;
    std::string what = "invoke " + file_ + " for " + actor_ + " at frame " + std::to_string(frame);
    for (const ContactArg& a : comp_.contacts) {
      const ContactChoice& c = contacts_[a.name];
      if (c.kind == 0 && !ids.empty()) {
        inv.contacts[a.name] = ids[static_cast<size_t>(c.object)];
        what += ", " + a.name + " = " + ids[static_cast<size_t>(c.object)];
      } else if (c.kind == 1) {
        inv.contacts[a.name] = glm::vec3(c.position[0], c.position[1], c.position[2]);
        char p[96];
        std::snprintf(p, sizeof p, ", %s at %.3f %.3f %.3f", a.name.c_str(), c.position[0], c.position[1], c.position[2]);
        what += p;
      }
    }
    act([&] {
      auto l = lock_ ? lock_() : std::unique_lock<std::mutex>();
      doc_.invokeCompetence(actor_, inv);
      invocation_ = -1;  // the sliders below then show the latest invocation
      return what;
    });
  }
  L("invoke");
}

void InvokeDialog::paramsSection() {
  auto L = [&](const std::string& n) {
    if (layout_) layout_("invoke." + n);
  };
  ImGui::Separator();
  ImGui::TextUnformatted("Parameters (per period)");
  const ActorDesc* actor = nullptr;
  for (const ActorDesc& a : doc_.scene().actors)
    if (a.id == actor_) actor = &a;
  std::vector<size_t> mine;  // this actor's invocations of this competence
  if (actor)
    for (size_t i = 0; i < actor->competences.size(); ++i)
      if (actor->competences[i].file == file_) mine.push_back(i);
  if (mine.empty()) {
    ImGui::TextDisabled("invoke the competence first: the sliders set that invocation's values");
    return;
  }
  if (invocation_ < 0 || std::find(mine.begin(), mine.end(), static_cast<size_t>(invocation_)) == mine.end())
    invocation_ = static_cast<int>(mine.back());
  const CompetenceInvocationDesc& inv = actor->competences[static_cast<size_t>(invocation_)];
  char cur[64];
  std::snprintf(cur, sizeof cur, "at %.2f s (#%d)", inv.time, invocation_);
  ImGui::SetNextItemWidth(200);
  if (ImGui::BeginCombo("invocation", cur)) {
    for (size_t i : mine) {
      char item[64];
      std::snprintf(item, sizeof item, "at %.2f s (#%zu)", actor->competences[i].time, i);
      if (ImGui::Selectable(item, static_cast<int>(i) == invocation_)) invocation_ = static_cast<int>(i), pending_.clear();
    }
    ImGui::EndCombo();
  }
  L("invocation");
  for (size_t p = 0; p < comp_.periods.size(); ++p) {
    const std::string& period = comp_.periods[p].name;
    char header[96];
    std::snprintf(header, sizeof header, "%s (from %.2f s of motion)", period.c_str(), comp_.periods[p].start);
    ImGui::PushID(period.c_str());
    const bool shown = ImGui::CollapsingHeader(header, ImGuiTreeNodeFlags_DefaultOpen);
    L("period." + period);
    if (!shown) {
      ImGui::PopID();
      continue;
    }
    std::vector<std::pair<const CompetenceParamSpec*, std::string>> rows;
    for (const CompetenceParamSpec& s : competenceParams()) {
      if (!s.perContact) rows.emplace_back(&s, "");
      else
        for (const ContactArg& a : comp_.contacts) rows.emplace_back(&s, a.name);
    }
    for (const auto& row : rows) {
      const CompetenceParamSpec& s = *row.first;
      const std::string& contact = row.second;
      const std::string name = contact.empty() ? std::string(s.name) : std::string(s.name) + " (" + contact + ")";
      const std::string key = "param." + period + "." + s.name + (contact.empty() ? "" : "." + contact);
      const Range r = rangeOf(comp_, static_cast<int>(p), s, contact);
      // The stored value, or where a fresh invocation starts.
      double stored = r.start;
      if (contact.empty()) {
        if (auto pi = inv.params.find(period); pi != inv.params.end())
          if (auto v = pi->second.find(s.name); v != pi->second.end()) stored = v->second;
      } else if (auto pi = inv.contactParams.find(period); pi != inv.contactParams.end()) {
        if (auto ci = pi->second.find(contact); ci != pi->second.end())
          if (auto v = ci->second.find(s.name); v != ci->second.end()) stored = v->second;
      }
      if (r.fixed) {
        ImGui::BeginDisabled();
        ImGui::Text("  %s = %.2f", name.c_str(), r.start);
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::TextDisabled("(fixed by the designer)");
        L(key);
        continue;
      }
      float v = pending_.count(key) ? pending_[key] : static_cast<float>(stored);
      ImGui::SetNextItemWidth(220);
      const bool moved = s.integer ? [&] {
        int i = static_cast<int>(std::lround(v));
        const bool m = ImGui::SliderInt(name.c_str(), &i, static_cast<int>(std::ceil(r.lo)), static_cast<int>(std::floor(r.hi)));
        v = static_cast<float>(i);
        return m;
      }()
                                   : ImGui::SliderFloat(name.c_str(), &v, static_cast<float>(r.lo), static_cast<float>(r.hi), "%.2f");
      L(key);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\ndesigner's range %.2f - %.2f, standard %.2f", s.doc, r.lo, r.hi, r.start);
      if (moved) pending_[key] = v;
      if (ImGui::IsItemDeactivatedAfterEdit() && pending_.count(key)) {
        const double want = pending_[key];
        pending_.erase(key);
        const size_t index = static_cast<size_t>(invocation_);
        act([&] {
          auto l = lock_ ? lock_() : std::unique_lock<std::mutex>();
          const double w = doc_.setCompetenceParam(actor_, index, period, s.name, contact, want);
          char what[160];
          std::snprintf(what, sizeof what, "set %s in %s = %.3f for %s", name.c_str(), period.c_str(), w, actor_.c_str());
          return std::string(what);
        });
        ImGui::PopID();
        return;  // the description changed under `inv`: the rest is drawn next frame
      }
    }
    ImGui::PopID();
  }
}

}  // namespace gp::gui
