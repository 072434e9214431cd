// Quarter car from C++: libeom's headers declare everything extern "C", so
// a C++ program includes them as they are.  The handles are held by
// std::unique_ptr with the library's free functions as deleters.  Checks
// that the body follows a steady road displacement one to one, as
// quarter_car.c does, and that the two modes are body bounce (about 1 Hz)
// and wheel hop (about 10 Hz).
//
//   c++ -std=c++11 -Wall -Wextra -pedantic quarter_car.cpp
//       $(pkg-config --cflags --libs eom) -o quarter_car_cpp   (one line)
//
// SPDX-License-Identifier: GPL-2.0-or-later
#include <eom/eom.h>
#include <eom/eom_analysis.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct system_deleter {
    void operator()(eom_system *s) const { eom_system_free(s); }
};
struct result_deleter {
    void operator()(eom_result *r) const { eom_result_free(r); }
};
struct analysis_deleter {
    void operator()(eom_analysis *a) const { eom_analysis_free(a); }
};
typedef std::unique_ptr<eom_system, system_deleter> system_ptr;
typedef std::unique_ptr<eom_result, result_deleter> result_ptr;
typedef std::unique_ptr<eom_analysis, analysis_deleter> analysis_ptr;

void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

// Throws on a failed call, with the system's message.
void check(int status, const eom_system *s, const char *what)
{
    if (status != EOM_OK)
        throw std::runtime_error(std::string(what) + ": " +
                                 (s ? eom_errmsg(s) : eom_strerror(status)));
}

class quarter_car {
  public:
    quarter_car(double mu, double ms, double ks, double kt, double cs)
        : sys_(eom_system_create("Quarter Car Model"))
    {
        if (!sys_)
            throw std::bad_alloc();
        mass("unsprung", mu, 0.3);
        mass("sprung", ms, 0.6);
        spring("tire", "unsprung", "ground", 0.15, kt, 0);
        spring("susp", "sprung", "unsprung", 0.45, ks, cs);

        eom_actuator_desc a;
        eom_actuator_init(&a);
        a.name = "z0";
        a.body1 = "unsprung";
        a.body2 = "ground";
        set3(a.location1, 0.05, 0, 0.3);
        set3(a.location2, 0.05, 0, 0);
        a.gain = kt;
        check(eom_add_actuator(sys_.get(), &a), sys_.get(), "actuator");

        eom_sensor_desc y;
        eom_sensor_init(&y);
        y.name = "z1";
        y.body1 = "sprung";
        y.body2 = "ground";
        set3(y.location1, 0, 0.05, 0.6);
        set3(y.location2, 0, 0.05, 0);
        check(eom_add_sensor(sys_.get(), &y), sys_.get(), "sensor");
    }

    result_ptr linearise() const
    {
        eom_result *r = nullptr;
        check(eom_linearise(sys_.get(), &r), sys_.get(), "eom_linearise");
        return result_ptr(r);
    }

  private:
    void mass(const char *name, double m, double z)
    {
        eom_body_desc b;
        eom_body_init(&b);
        b.name = name;
        b.mass = m;
        set3(b.location, 0, 0, z);
        check(eom_add_body(sys_.get(), &b), sys_.get(), name);
        eom_weight_desc w;
        eom_weight_init(&w);
        w.body = name;
        check(eom_add_weight(sys_.get(), &w), sys_.get(), name);
        eom_rigid_point_desc p;
        eom_rigid_point_init(&p);
        p.body1 = name;
        p.body2 = "ground";
        set3(p.location, 0, 0, z);
        p.forces = 2;
        p.moments = 3;
        set3(p.axis, 0, 0, 1);
        check(eom_add_rigid_point(sys_.get(), &p), sys_.get(), name);
    }

    void spring(const char *name, const char *b1, const char *b2, double z, double k, double c)
    {
        eom_flex_point_desc f;
        eom_flex_point_init(&f);
        f.name = name;
        f.body1 = b1;
        f.body2 = b2;
        set3(f.location, 0, 0, z);
        f.forces = 1;
        f.moments = 0;
        set3(f.axis, 0, 0, 1);
        f.stiffness[0] = k;
        f.damping[0] = c;
        check(eom_add_flex_point(sys_.get(), &f), sys_.get(), name);
    }

    system_ptr sys_;
};

} // namespace

int main()
{
    try {
        std::printf("libeom %s (header %s)\n", eom_version_string(), EOM_VERSION_STRING);
        quarter_car car(50, 500, 18000, 180000, 1500);
        result_ptr res = car.linearise();

        eom_analysis_options opts;
        eom_analysis_options_init(&opts);
        opts.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_GAIN;
        eom_analysis *raw = nullptr;
        if (eom_analyse_result(res.get(), &opts, &raw) != EOM_OK)
            throw std::runtime_error("eom_analyse_result failed");
        analysis_ptr an(raw);

        const int n = eom_analysis_eigen_count(an.get());
        const double *fn = eom_analysis_eigen_property(an.get(), EOM_NATURAL_FREQUENCY_HZ);
        std::vector<double> freqs(fn, fn + n);
        bool bounce = false, hop = false;
        for (double f : freqs) {
            std::printf("mode at %.4f Hz\n", f);
            bounce = bounce || (f > 0.8 && f < 1.5);
            hop = hop || (f > 8 && f < 15);
        }

        int rows = 0, cols = 0;
        const double *G = eom_analysis_gain(an.get(), &rows, &cols);
        if (!G || rows != 1 || cols != 1)
            throw std::runtime_error("no steady-state gain");
        std::printf("z1/z0 at 0 Hz: %.9f\n", G[0]);
        if (std::fabs(G[0] - 1) > 1e-8 || !bounce || !hop) {
            std::fprintf(stderr, "quarter_car_cpp: unexpected results\n");
            return 1;
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "quarter_car_cpp: %s\n", e.what());
        return 1;
    }
    return 0;
}
