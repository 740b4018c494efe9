#include "world/steersuite/steersuite_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "comms/error.h"

namespace gp::steersuite {

namespace {

// ---------------------------------------------------------------------------------------------
// The XML reader. Small on purpose: the test cases use elements, text, comments, a declaration
// (sometimes misplaced) and namespace attributes, nothing else.

class XmlParser {
 public:
  XmlParser(const std::string& text, const std::string& file) : s_(text), file_(file) {}

  XmlElement parseDocument() {
    skipMisc();
    if (pos_ >= s_.size() || s_[pos_] != '<') fail("expected the root element");
    XmlElement root = parseElement(0);
    skipMisc();
    if (pos_ < s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw Error(file_ + ":" + std::to_string(line_) + ": " + why); }

  bool startsWith(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }
  void advance(size_t n) {
    for (size_t i = 0; i < n && pos_ < s_.size(); ++i, ++pos_)
      if (s_[pos_] == '\n') ++line_;
  }
  void skipUntil(const char* end, const char* what) {
    const size_t at = s_.find(end, pos_);
    if (at == std::string::npos) fail(std::string("unterminated ") + what);
    advance(at + std::char_traits<char>::length(end) - pos_);
  }
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skipSpace() {
    while (pos_ < s_.size() && isSpace(s_[pos_])) advance(1);
  }
  // Comments, processing instructions (the XML declaration included, wherever it sits), DOCTYPE.
  bool skipOneMisc() {
    if (startsWith("<!--")) {
      skipUntil("-->", "comment");
      return true;
    }
    if (startsWith("<?")) {
      skipUntil("?>", "processing instruction or XML declaration");
      return true;
    }
    if (startsWith("<!DOCTYPE")) {
      skipUntil(">", "DOCTYPE");
      return true;
    }
    return false;
  }
  void skipMisc() {
    for (;;) {
      skipSpace();
      if (!skipOneMisc()) return;
    }
  }
  static bool isNameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':' ||
           static_cast<unsigned char>(c) >= 0x80;
  }
  std::string parseName() {
    const size_t start = pos_;
    while (pos_ < s_.size() && isNameChar(s_[pos_])) advance(1);
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }
  static std::string localName(const std::string& qname) {
    const size_t colon = qname.rfind(':');
    return colon == std::string::npos ? qname : qname.substr(colon + 1);
  }
  // Character data with the five predefined entities and numeric references replaced.
  std::string decode(const std::string& raw) const {
    std::string out;
    out.reserve(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail("'&' without a closing ';'");
      const std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (!ent.empty() && ent[0] == '#') {
        const bool hex = ent.size() > 1 && (ent[1] == 'x' || ent[1] == 'X');
        char* end = nullptr;
        const long code = std::strtol(ent.c_str() + (hex ? 2 : 1), &end, hex ? 16 : 10);
        if (*end != '\0' || code <= 0 || code > 0x10FFFF) fail("bad character reference &" + ent + ";");
        // UTF-8 encode.
        if (code < 0x80) out += char(code);
        else if (code < 0x800) out += char(0xC0 | (code >> 6)), out += char(0x80 | (code & 0x3F));
        else if (code < 0x10000)
          out += char(0xE0 | (code >> 12)), out += char(0x80 | ((code >> 6) & 0x3F)), out += char(0x80 | (code & 0x3F));
        else
          out += char(0xF0 | (code >> 18)), out += char(0x80 | ((code >> 12) & 0x3F)),
              out += char(0x80 | ((code >> 6) & 0x3F)), out += char(0x80 | (code & 0x3F));
      } else {
        fail("unknown entity &" + ent + ";");
      }
      i = semi;
    }
    return out;
  }
  static std::string trim(const std::string& t) {
    size_t a = 0, b = t.size();
    while (a < b && isSpace(t[a])) ++a;
    while (b > a && isSpace(t[b - 1])) --b;
    return t.substr(a, b - a);
  }

  XmlElement parseElement(int depth) {
    if (depth > 64) fail("elements nested too deeply");
    XmlElement e;
    e.line = line_;
    advance(1);  // '<'
    const std::string qname = parseName();
    e.name = localName(qname);
    for (;;) {
      skipSpace();
      if (pos_ >= s_.size()) fail("unterminated start tag <" + qname + ">");
      if (startsWith("/>")) {
        advance(2);
        return e;
      }
      if (s_[pos_] == '>') {
        advance(1);
        break;
      }
      const std::string attr = parseName();
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '=') fail("attribute '" + attr + "' without a value");
      advance(1);
      skipSpace();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("attribute '" + attr + "' value not quoted");
      const char q = s_[pos_];
      advance(1);
      const size_t end = s_.find(q, pos_);
      if (end == std::string::npos) fail("unterminated value of attribute '" + attr + "'");
      e.attributes.emplace_back(attr, decode(s_.substr(pos_, end - pos_)));
      advance(end + 1 - pos_);
    }
    std::string text;
    for (;;) {
      if (pos_ >= s_.size()) fail("element <" + qname + "> (line " + std::to_string(e.line) + ") is not closed");
      if (startsWith("</")) {
        advance(2);
        const std::string close = parseName();
        if (close != qname)
          fail("</" + close + "> closes <" + qname + "> opened on line " + std::to_string(e.line));
        skipSpace();
        if (pos_ >= s_.size() || s_[pos_] != '>') fail("expected '>' after </" + close);
        advance(1);
        e.text = trim(text);
        return e;
      }
      if (startsWith("<![CDATA[")) {
        advance(9);
        const size_t end = s_.find("]]>", pos_);
        if (end == std::string::npos) fail("unterminated CDATA section");
        text += s_.substr(pos_, end - pos_);
        advance(end + 3 - pos_);
        continue;
      }
      if (skipOneMisc()) continue;
      if (s_[pos_] == '<') {
        e.children.push_back(parseElement(depth + 1));
        continue;
      }
      const size_t end = s_.find('<', pos_);
      const size_t stop = end == std::string::npos ? s_.size() : end;
      text += decode(s_.substr(pos_, stop - pos_));
      advance(stop - pos_);
    }
  }

  const std::string& s_;
  const std::string& file_;
  size_t pos_ = 0;
  int line_ = 1;
};

// ---------------------------------------------------------------------------------------------
// The test-case content.

class CaseReader {
 public:
  explicit CaseReader(const std::string& file) : file_(file) {}

  TestCase read(const XmlElement& root) {
    TestCase tc;
    tc.file = file_;
    if (root.name != "SteerBenchTestCase" && root.name != "SteerSuiteSubSpace")
      fail(root, "root element is <" + root.name + ">, not <SteerBenchTestCase>: not a SteerSuite test case");
    if (root.children.empty() || root.children[0].name != "header")
      fail(root, "<header> must be the first child of <" + root.name + ">");
    bool headerSeen = false;
    for (const XmlElement& c : root.children) {
      if (c.name == "header") {
        if (headerSeen) fail(c, "a second <header>");
        headerSeen = true;
        header(c, tc);
      } else if (c.name == "suggestedCameraView") {
        tc.cameras.push_back(camera(c));
      } else if (c.name == "agent") {
        tc.agents.push_back(agent(c, AgentSpec::Agent));
      } else if (c.name == "agentRegion") {
        tc.agents.push_back(agentRegion(c));
      } else if (c.name == "agentEmitter") {
        tc.emitters.push_back(agent(c, AgentSpec::Emitter));
      } else if (c.name == "obstacle") {
        ObstacleSpec o;
        o.kind = ObstacleSpec::Box;
        o.line = c.line;
        o.bounds = bounds(c);
        tc.obstacles.push_back(o);
      } else if (c.name == "circleObstacle") {
        tc.obstacles.push_back(circle(c));
      } else if (c.name == "orientedBoxObstacle") {
        tc.obstacles.push_back(orientedBox(c, false));
      } else if (c.name == "orientedWallObstacle") {
        tc.obstacles.push_back(orientedBox(c, true));
      } else if (c.name == "polygonObstacle") {
        tc.obstacles.push_back(polygon(c));
      } else if (c.name == "obstacleRegion") {
        tc.obstacles.push_back(obstacleRegion(c));
      } else {
        unknown(c, root);
      }
    }
    return tc;
  }

 private:
  [[noreturn]] void fail(const XmlElement& e, const std::string& why) const {
    throw Error(file_ + ":" + std::to_string(e.line) + ": " + why);
  }
  [[noreturn]] void unknown(const XmlElement& c, const XmlElement& parent) const {
    fail(c, "unknown element <" + c.name + "> inside <" + parent.name + ">");
  }
  static void noChildren(const CaseReader& r, const XmlElement& e) {
    if (!e.children.empty()) r.fail(e.children[0], "<" + e.name + "> holds a value, not elements");
  }
  float number(const XmlElement& e) const {
    noChildren(*this, e);
    if (e.text.empty()) fail(e, "<" + e.name + "> is empty; expected a number");
    errno = 0;
    char* end = nullptr;
    const float v = std::strtof(e.text.c_str(), &end);
    if (end == e.text.c_str() || *end != '\0') fail(e, "<" + e.name + ">: '" + e.text + "' is not a number");
    if (!std::isfinite(v)) fail(e, "<" + e.name + ">: '" + e.text + "' is not a finite number");
    return v;
  }
  int integer(const XmlElement& e, int lo, int hi) const {
    noChildren(*this, e);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(e.text.c_str(), &end, 10);
    if (e.text.empty() || *end != '\0' || errno) fail(e, "<" + e.name + ">: '" + e.text + "' is not an integer");
    if (v < lo || v > hi)
      fail(e, "<" + e.name + ">: " + e.text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(v);
  }
  bool boolean(const XmlElement& e) const {
    noChildren(*this, e);
    if (e.text == "true") return true;
    if (e.text == "false") return false;
    fail(e, "<" + e.name + ">: '" + e.text + "' is neither 'true' nor 'false'");
  }
  std::string text(const XmlElement& e) const {
    noChildren(*this, e);
    return e.text;
  }

  Bounds bounds(const XmlElement& e) const {
    Bounds b;
    bool seen[6] = {};
    static const char* names[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
    float* fields[6] = {&b.xmin, &b.xmax, &b.ymin, &b.ymax, &b.zmin, &b.zmax};
    for (const XmlElement& c : e.children) {
      int k = -1;
      for (int i = 0; i < 6; ++i)
        if (c.name == names[i]) k = i;
      if (k < 0) unknown(c, e);
      if (seen[k]) fail(c, "<" + c.name + "> given twice in <" + e.name + ">");
      seen[k] = true;
      *fields[k] = number(c);
    }
    for (int i = 0; i < 6; ++i)
      if (!seen[i]) fail(e, std::string("<") + e.name + "> lacks <" + names[i] + "> (a box needs all six bounds)");
    return b;
  }

  // Either x, y and z, or a single <random>; exactly one of the two forms.
  void tripleOrRandom(const XmlElement& e, glm::vec3& v, bool& isRandom, bool allowRandom = true) const {
    bool seen[3] = {};
    bool randomSeen = false;
    bool randomValue = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "x" || c.name == "y" || c.name == "z") {
        const int k = c.name[0] - 'x';
        if (seen[k]) fail(c, "<" + c.name + "> given twice in <" + e.name + ">");
        seen[k] = true;
        v[k] = number(c);
      } else if (c.name == "random") {
        if (!allowRandom) fail(c, "<" + e.name + "> cannot be random");
        if (randomSeen) fail(c, "<random> given twice in <" + e.name + ">");
        randomSeen = true;
        randomValue = boolean(c);
      } else {
        unknown(c, e);
      }
    }
    const int n = seen[0] + seen[1] + seen[2];
    if (randomSeen && n > 0) fail(e, "<" + e.name + "> gives both x/y/z and <random>; give one form");
    if (!randomSeen && n != 3) {
      if (n == 0) fail(e, "<" + e.name + "> gives neither x, y, z nor <random>");
      fail(e, std::string("<") + e.name + "> lacks <" + (!seen[0] ? "x" : !seen[1] ? "y" : "z") + ">");
    }
    isRandom = randomSeen && randomValue;
  }

  void header(const XmlElement& e, TestCase& tc) const {
    bool version = false, world = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "version") {
        tc.version = text(c);
        if (tc.version != "1.0" && tc.version != "1.1" && tc.version != "1.2")
          fail(c, "version '" + tc.version + "' is not one of 1.0, 1.1, 1.2");
        version = true;
      } else if (c.name == "name") {
        tc.name = text(c);
      } else if (c.name == "description") {
        tc.description = text(c);
      } else if (c.name == "passingCriteria") {
        tc.passingCriteria = text(c);
      } else if (c.name == "worldBounds") {
        tc.worldBounds = bounds(c);
        world = true;
      } else {
        unknown(c, e);
      }
    }
    if (!version) fail(e, "<header> lacks <version>");
    if (!world) fail(e, "<header> lacks <worldBounds>");
  }

  CameraView camera(const XmlElement& e) const {
    CameraView v;
    bool r = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "position") tripleOrRandom(c, v.position, r, false);
      else if (c.name == "lookat") tripleOrRandom(c, v.lookat, r, false);
      else if (c.name == "up") tripleOrRandom(c, v.up, r, false);
      else if (c.name == "fovy") v.fovy = number(c);
      else unknown(c, e);
    }
    return v;
  }

  InitialConditions initialConditions(const XmlElement& e) const {
    InitialConditions ic;
    for (const XmlElement& c : e.children) {
      if (c.name == "radius") {
        ic.radius = number(c);
        ic.hasRadius = true;
        if (!(ic.radius > 0)) fail(c, "<radius> must be > 0");
      } else if (c.name == "speed") {
        ic.speed = number(c);
        ic.hasSpeed = true;
      } else if (c.name == "position") {
        tripleOrRandom(c, ic.position, ic.positionRandom);
        ic.hasPosition = true;
      } else if (c.name == "direction") {
        tripleOrRandom(c, ic.direction, ic.directionRandom);
        ic.hasDirection = true;
      } else if (c.name == "color") {
        // r, g, b or random; read as a triple with those names.
        bool seen = false;
        for (const XmlElement& k : c.children) {
          if (k.name == "r") ic.color.r = number(k), seen = true;
          else if (k.name == "g") ic.color.g = number(k), seen = true;
          else if (k.name == "b") ic.color.b = number(k), seen = true;
          else if (k.name == "random") ic.colorRandom = boolean(k);
          else unknown(k, c);
        }
        ic.hasColor = seen || ic.colorRandom;
      }
      // Anything else inside initialConditions is ignored, as SteerSuite's reader does.
    }
    return ic;
  }

  void requireConditions(const XmlElement& e, const InitialConditions& ic, bool needPosition) const {
    // SteerSuite supplies no defaults; a missing value is undefined there, an error here.
    if (!ic.hasRadius) fail(e, "<initialConditions> lacks <radius>");
    if (!ic.hasSpeed) fail(e, "<initialConditions> lacks <speed>");
    if (!ic.hasDirection) fail(e, "<initialConditions> lacks <direction>");
    if (needPosition && !ic.hasPosition) fail(e, "<initialConditions> lacks <position>");
  }

  void behaviour(const XmlElement& e, Goal& g) const {
    for (const XmlElement& c : e.children) {
      if (c.name == "SteeringAlgorithm") {
        g.steeringAlgorithm = text(c);
      } else if (c.name == "Parameters") {
        for (const XmlElement& p : c.children) {
          if (p.name != "parameter") unknown(p, c);
          std::string key, value;
          bool hasKey = false;
          for (const XmlElement& kv : p.children) {
            if (kv.name == "key") key = text(kv), hasKey = true;
            else if (kv.name == "value") value = text(kv);
            else unknown(kv, p);
          }
          if (!hasKey) fail(p, "<parameter> lacks <key>");
          g.parameters.emplace_back(key, value);
        }
      } else {
        unknown(c, e);
      }
    }
  }

  Goal goal(const XmlElement& e) const {
    static const std::pair<const char*, Goal::Type> types[] = {
        {"seekStaticTarget", Goal::SeekStaticTarget},       {"fleeStaticTarget", Goal::FleeStaticTarget},
        {"seekDynamicTarget", Goal::SeekDynamicTarget},     {"fleeDynamicTarget", Goal::FleeDynamicTarget},
        {"flowStaticDirection", Goal::FlowStaticDirection}, {"flowDynamicDirection", Goal::FlowDynamicDirection},
        {"idle", Goal::Idle},                               {"groupTarget", Goal::GroupTarget},
        {"seekAxisAlignedBoxRegion", Goal::SeekAxisAlignedBoxRegion}};
    Goal g;
    g.line = e.line;
    bool known = false;
    for (const auto& [n, t] : types)
      if (e.name == n) g.type = t, known = true;
    if (!known) fail(e, "unknown goal type <" + e.name + "> in <goalSequence>");
    for (const XmlElement& c : e.children) {
      bool r = false;
      if (c.name == "targetLocation") {
        tripleOrRandom(c, g.targetLocation, r);
        g.targetIsRandom = r;  // each target child resets the shared flag
      } else if (c.name == "targetDirection") {
        tripleOrRandom(c, g.targetDirection, r);
        g.targetIsRandom = r;
      } else if (c.name == "random") {
        if (boolean(c)) g.targetIsRandom = true;  // 'false' never clears it
      } else if (c.name == "targetName") {
        g.targetName = text(c);
      } else if (c.name == "type") {
        g.flowType = text(c);
      } else if (c.name == "desiredSpeed") {
        g.desiredSpeed = number(c);
        g.hasDesiredSpeed = true;
      } else if (c.name == "timeDuration") {
        g.timeDuration = number(c);
      } else if (c.name == "goalRegionBounds") {
        g.goalRegion = bounds(c);
        g.hasGoalRegion = true;
      } else if (c.name == "Behaviour") {
        behaviour(c, g);
      }
      // Other children of a goal are ignored, as SteerSuite's reader does (files carry `state`, `flowType`).
    }
    if (!g.hasDesiredSpeed) fail(e, "<" + e.name + "> lacks <desiredSpeed>");
    if (!(g.desiredSpeed >= 0)) fail(e, "<desiredSpeed> must be >= 0");
    if (g.type == Goal::SeekAxisAlignedBoxRegion && !g.hasGoalRegion)
      fail(e, "<seekAxisAlignedBoxRegion> lacks <goalRegionBounds>");
    return g;
  }

  std::vector<Goal> goalSequence(const XmlElement& e) const {
    std::vector<Goal> goals;
    for (const XmlElement& c : e.children) goals.push_back(goal(c));
    if (goals.empty()) fail(e, "<goalSequence> has no goal");
    return goals;
  }

  AgentSpec agent(const XmlElement& e, AgentSpec::Kind kind) const {
    AgentSpec a;
    a.kind = kind;
    a.line = e.line;
    bool ic = false, gs = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "name") a.name = text(c);
      else if (c.name == "initialConditions") a.init = initialConditions(c), ic = true;
      else if (c.name == "goalSequence") a.goals = goalSequence(c), gs = true;
      else unknown(c, e);
    }
    if (!ic) fail(e, "<" + e.name + "> lacks <initialConditions>");
    if (!gs) fail(e, "<" + e.name + "> lacks <goalSequence>");
    requireConditions(e, a.init, true);
    return a;
  }

  AgentSpec agentRegion(const XmlElement& e) const {
    AgentSpec a;
    a.kind = AgentSpec::Region;
    a.line = e.line;
    bool n = false, rb = false, ic = false, gs = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "numAgents") a.numAgents = integer(c, 0, 100000), n = true;
      else if (c.name == "regionBounds") a.regionBounds = bounds(c), rb = true;
      else if (c.name == "initialConditions") a.init = initialConditions(c), ic = true;
      else if (c.name == "goalSequence") a.goals = goalSequence(c), gs = true;
      else unknown(c, e);
    }
    if (!n) fail(e, "<agentRegion> lacks <numAgents>");
    if (!rb) fail(e, "<agentRegion> lacks <regionBounds>");
    if (!ic) fail(e, "<agentRegion> lacks <initialConditions>");
    if (!gs) fail(e, "<agentRegion> lacks <goalSequence>");
    requireConditions(e, a.init, false);
    return a;
  }

  ObstacleSpec circle(const XmlElement& e) const {
    ObstacleSpec o;
    o.kind = ObstacleSpec::Circle;
    o.line = e.line;
    bool r = false, h = false, p = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "radius") o.radius = number(c), r = true;
      else if (c.name == "height") o.height = number(c), h = true;
      else if (c.name == "position") tripleOrRandom(c, o.position, o.positionRandom), p = true;
      else unknown(c, e);
    }
    if (!r || !h || !p) fail(e, std::string("<circleObstacle> lacks <") + (!r ? "radius" : !h ? "height" : "position") + ">");
    if (!(o.radius > 0)) fail(e, "<circleObstacle> radius must be > 0");
    return o;
  }

  ObstacleSpec orientedBox(const XmlElement& e, bool wall) const {
    ObstacleSpec o;
    o.kind = wall ? ObstacleSpec::OrientedWall : ObstacleSpec::OrientedBox;
    o.line = e.line;
    bool t = false, s = false, p = false;
    for (const XmlElement& c : e.children) {
      bool r = false;
      if (c.name == "thetaY") o.thetaY = number(c), t = true;
      else if (c.name == "size") tripleOrRandom(c, o.size, r, false), s = true;
      else if (c.name == "position") tripleOrRandom(c, o.position, o.positionRandom), p = true;
      else if (wall && c.name == "doorway") {
        for (const XmlElement& d : c.children) {
          if (d.name == "value") o.doorLocation = number(d);
          else if (d.name == "doorRadius") o.doorRadius = number(d);
          else if (d.name == "random") o.doorRandom = boolean(d);
          else unknown(d, c);
        }
      } else {
        unknown(c, e);
      }
    }
    if (!t || !s || !p) fail(e, "<" + e.name + "> lacks <" + (!t ? "thetaY" : !s ? "size" : "position") + ">");
    return o;
  }

  ObstacleSpec polygon(const XmlElement& e) const {
    ObstacleSpec o;
    o.kind = ObstacleSpec::Polygon;
    o.line = e.line;
    for (const XmlElement& c : e.children) {
      if (c.name != "vertex") unknown(c, e);
      glm::vec3 v{0.0f};
      bool r = false;
      tripleOrRandom(c, v, r, false);
      o.vertices.push_back(v);
    }
    if (o.vertices.size() < 3) fail(e, "<polygonObstacle> needs at least 3 vertices");
    return o;
  }

  ObstacleSpec obstacleRegion(const XmlElement& e) const {
    ObstacleSpec o;
    o.kind = ObstacleSpec::Region;
    o.line = e.line;
    bool n = false, rb = false, s = false, h = false;
    for (const XmlElement& c : e.children) {
      if (c.name == "numObstacles") o.numObstacles = integer(c, 0, 1000000), n = true;
      else if (c.name == "regionBounds") o.regionBounds = bounds(c), rb = true;
      else if (c.name == "obstacleSize") o.obstacleSize = number(c), s = true;
      else if (c.name == "obstacleHeight") o.obstacleHeight = number(c), h = true;
      else unknown(c, e);
    }
    if (!n || !rb || !s || !h)
      fail(e, std::string("<obstacleRegion> lacks <") +
                  (!n ? "numObstacles" : !rb ? "regionBounds" : !s ? "obstacleSize" : "obstacleHeight") + ">");
    if (!(o.obstacleSize > 0)) fail(e, "<obstacleSize> must be > 0");
    return o;
  }

  const std::string& file_;
};

}  // namespace

const char* goalTypeName(Goal::Type t) {
  switch (t) {
    case Goal::SeekStaticTarget: return "seekStaticTarget";
    case Goal::FleeStaticTarget: return "fleeStaticTarget";
    case Goal::SeekDynamicTarget: return "seekDynamicTarget";
    case Goal::FleeDynamicTarget: return "fleeDynamicTarget";
    case Goal::FlowStaticDirection: return "flowStaticDirection";
    case Goal::FlowDynamicDirection: return "flowDynamicDirection";
    case Goal::Idle: return "idle";
    case Goal::GroupTarget: return "groupTarget";
    case Goal::SeekAxisAlignedBoxRegion: return "seekAxisAlignedBoxRegion";
  }
  return "?";
}

XmlElement parseXml(const std::string& text, const std::string& fileNameForMessages) {
  return XmlParser(text, fileNameForMessages).parseDocument();
}

TestCase parseTestCase(const std::string& text, const std::string& fileNameForMessages) {
  const XmlElement root = parseXml(text, fileNameForMessages);
  return CaseReader(fileNameForMessages).read(root);
}

TestCase readTestCase(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return parseTestCase(ss.str(), path);
}

}  // namespace gp::steersuite
