#pragma once
// CompetenceDesignerWindow: the designer's dialog (thesis 5.5, Figures 5.4, 5.6, 5.7, 5.14a) over
// CompetenceDesigner, the library's API - the window holds no competence logic of its own. Load a
// BVH clip and scrub it; name a period at the current time; add a contact argument at a
// place-holder position; add a contact point for an end effector at the current time; set each
// secondary-action parameter per period as minimum, maximum, standard or fixed; save; open.
// Every action is one API call; an error is shown in the window and changes nothing.
#include <functional>
#include <string>

#include "agents/competence/competence_designer.h"

namespace gp::gui {

class CompetenceDesignerWindow {
 public:
  // layout(name): called after each widget so scripts can find it (the viewer's --log-events);
  // logged(what): each action's result.
  CompetenceDesignerWindow(std::function<void(const std::string&)> layout, std::function<void(const std::string&)> logged);
  bool open = false;
  // Draws the window when open (inside an ImGui frame).
  void draw();
  const CompetenceDesigner& designer() const { return d_; }
  // Once saved: the file written (the viewer makes it the active competence).
  const std::string& savedPath() const { return saved_; }

 private:
  template <class F>
  void act(const std::string& what, F&& f);
  CompetenceDesigner d_;
  std::function<void(const std::string&)> layout_, logged_;
  std::string status_, saved_;
  char motion_[512] = "motions/drink.bvh";
  char file_[512] = "";  // the competence file to save or open
  char period_[64] = "reach";
  char contact_[64] = "can";
  float time_ = 0;          // s of motion: the designer's current time
  float placeholder_[3] = {0.3f, 0.9f, 0.4f};  // m, motion frame
  int effector_ = 0;        // EndEffector index
  int paramPeriod_ = 0;
};

}  // namespace gp::gui
