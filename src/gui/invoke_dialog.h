#pragma once
// InvokeDialog: invoking a competence through a dialog box (thesis Figure 5.8a) and setting its
// secondary-action parameters (5.7, Figure 5.14). Each contact of the competence takes an object
// of the scene, numerical coordinates (x, y, z, m, world), or its original position; "Invoke"
// makes one Document::invokeCompetence edit at the current frame. Below, for one of the actor's
// invocations of the competence, one slider per period and parameter (per contact for per-contact
// parameters), ranged by the designer's minimum and maximum and starting at the designer's standard
// value; a parameter the designer fixed is shown with its value but cannot be changed. Releasing a
// slider makes one Document::setCompetenceParam edit (undoable). The dialog holds no behaviour.
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "agents/competence/competence.h"
#include "agents/scene/document.h"

namespace gp::gui {

class InvokeDialog {
 public:
  // layout(name): after each widget, for scripts; logged(what): each edit's result or error;
  // lock(): exclusive access to the simulation for the edits (an empty lock when not threaded).
  InvokeDialog(Document& doc, std::function<void(const std::string&)> layout, std::function<void(const std::string&)> logged,
               std::function<std::unique_lock<std::mutex>()> lock);
  bool open = false;
  // Opens the dialog for `actor` and the competence `file` (as scenes name it). Throws gp::Error
  // when the competence cannot be read.
  void show(const std::string& actor, const std::string& file);
  // Draws the window when open (inside an ImGui frame); `frame` is the timeline's current frame.
  void draw(int frame);
  const std::string& actor() const { return actor_; }
  const std::string& file() const { return file_; }

  // What a slider offers for a parameter in a period: [lo, hi] from the designer's bounds (the
  // parameter's own range where none is given), the value it starts at, and whether it is fixed.
  struct Range {
    double lo = 0, hi = 1, start = 0;
    bool fixed = false;
  };
  static Range rangeOf(const Competence& c, int period, const CompetenceParamSpec& spec, const std::string& contact);

 private:
  struct ContactChoice {
    int kind = 0;  // 0 an object, 1 a position, 2 the original position (left out)
    int object = 0;
    float position[3] = {0, 0, 0};  // m, world
  };
  void contactsSection(int frame);
  void paramsSection();
  template <class F>
  void act(F&& f);

  Document& doc_;
  std::function<void(const std::string&)> layout_, logged_;
  std::function<std::unique_lock<std::mutex>()> lock_;
  std::string actor_, file_, status_;
  Competence comp_;
  std::map<std::string, ContactChoice> contacts_;  // contact name -> the dialog's choice
  int invocation_ = -1;                            // index in the actor's competences; -1: the latest of this file
  std::map<std::string, float> pending_;           // slider id -> value while it is being dragged
};

}  // namespace gp::gui
