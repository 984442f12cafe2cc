// Against the installed contacto::model alone: the shipped HRP-2 (installed data) weighs what its
// URDF's <mass> elements add up to, read here by a plain text scan.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <contacto/model/model.hpp>

int main() {
  const std::string urdf = std::string(CONTACTO_INSTALLED_DATA_DIR) + "/robots/hrp2/hrp2.urdf";
  const contacto::Model model = contacto::Model::fromUrdfFile(urdf);
  std::ifstream in(urdf);
  std::stringstream text;
  text << in.rdbuf();
  double sum = 0.0;
  const std::string s = text.str(), key = "<mass value=\"";
  for (auto at = s.find(key); at != std::string::npos; at = s.find(key, at + 1)) sum += std::stod(s.substr(at + key.size()));
  std::printf("%s: %d joints, %.6f kg (URDF masses: %.6f kg)\n", model.name().c_str(), model.nq(), model.totalMass(), sum);
  return sum > 0.0 && std::abs(model.totalMass() - sum) < 1e-9 * sum ? 0 : 1;
}
