#include <dem/contact_model.h>

namespace interlock::dem
{
  ContactModel ContactModel::linear(const LinearSpring &sphere_sphere, const LinearSpring &sphere_wall)
  {
    ContactModel m;
    m.kind          = ContactLawKind::linear;
    m.linear_sphere = {sphere_sphere};
    m.linear_wall   = {sphere_wall};
    return m;
  }

  ContactModel ContactModel::linear_with_geogrid(const LinearSpring &grain, const LinearSpring &geogrid,
                                                 const LinearSpring &grain_wall)
  {
    ContactModel m  = linear(grain, grain_wall);
    m.n_materials   = 2;
    m.linear_sphere = {grain, geogrid, geogrid, geogrid};
    m.linear_wall   = {grain_wall, grain_wall};
    return m;
  }

  ContactModel ContactModel::hertz_mindlin(const ElasticMaterial &particle, const ElasticMaterial &wall,
                                           const double friction_sphere, const double friction_wall,
                                           const double restitution_sphere, const double restitution_wall)
  {
    ContactModel m;
    m.kind    = ContactLawKind::hertz_mindlin;
    m.elastic = {particle};

    HertzMindlin pp;
    pp.effective_young = effective_young_modulus(particle, particle);
    pp.effective_shear = effective_shear_modulus(particle, particle);
    pp.friction        = friction_sphere;
    pp.damping         = hertz_damping_coefficient(restitution_sphere);

    HertzMindlin pw;
    pw.effective_young = effective_young_modulus(particle, wall);
    pw.effective_shear = effective_shear_modulus(particle, wall);
    pw.friction        = friction_wall;
    pw.damping         = hertz_damping_coefficient(restitution_wall);

    m.hertz_sphere = {pp};
    m.hertz_wall   = {pw};
    return m;
  }

  std::string ContactModel::name() const
  {
    return kind == ContactLawKind::linear ? "linear spring (PFC linear model)" : "Hertz-Mindlin";
  }
} // namespace interlock::dem
