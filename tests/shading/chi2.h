// One chi-square goodness-of-fit harness for every sampling routine (pbrt-v4's bsdfs_test.cpp,
// Mitsuba's chi2.py): directions on the sphere binned over (cos theta, phi) with equal-area
// cells, the expected count of each cell integrated numerically from the pdf, cells expecting
// fewer than 5 samples pooled, and the p-value of the statistic from the regularised upper
// incomplete gamma function. Samples that the routine rejects (nothing returned, or a delta
// lobe) fall into one extra cell that expects N (1 - integral of the pdf).
#pragma once

#include "core/math.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace illum::test {

/// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes' gammq: series for x < a + 1,
/// Lentz's continued fraction otherwise).
inline double incomplete_gamma_q(double a, double x) {
    if (x <= 0.0) return 1.0;
    double gln = std::lgamma(a);
    if (x < a + 1.0) {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int n = 0; n < 10000; ++n) {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

/// The p-value of a chi-square statistic with `dof` degrees of freedom.
inline double chi2_p_value(double statistic, int dof) {
    return incomplete_gamma_q(0.5 * dof, 0.5 * statistic);
}

/// Šidák's corrected significance level for `tests` independent tests at overall level alpha.
inline double sidak_alpha(double alpha, int tests) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / tests);
}

struct Chi2Result {
    double statistic = 0.0;
    int dof = 0;
    double p_value = 0.0;
    double pdf_integral = 0.0;  ///< the numerically integrated pdf over the sphere
    std::string table;          ///< observed / expected per cell, for failure messages
};

struct Chi2Options {
    int theta_res = 16;  ///< cells in cos theta (equal area), even: the equator is a cell edge
    int phi_res = 32;
    int samples = 1000000;
    int sub = 8;  ///< quadrature points per cell and axis (midpoint rule)
    uint32_t seed = 1;
};

/// sample(u) -> a unit direction or nothing (rejected / delta); pdf(w) -> solid-angle density.
inline Chi2Result chi2_test(const std::function<std::optional<Vec3>(Vec2)>& sample,
                            const std::function<double(const Vec3&)>& pdf,
                            const Chi2Options& o = {}) {
    const int cells = o.theta_res * o.phi_res;
    std::vector<double> observed(cells + 1, 0.0), expected(cells + 1, 0.0);
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    auto cell_of = [&](const Vec3& w) {
        double z = std::clamp(static_cast<double>(w.z), -1.0, 1.0);
        double phi = std::atan2(static_cast<double>(w.y), static_cast<double>(w.x));
        if (phi < 0.0) phi += 2.0 * M_PI;
        int i = std::min(o.theta_res - 1, static_cast<int>((z + 1.0) * 0.5 * o.theta_res));
        int j = std::min(o.phi_res - 1, static_cast<int>(phi / (2.0 * M_PI) * o.phi_res));
        return i * o.phi_res + j;
    };
    for (int n = 0; n < o.samples; ++n) {
        Vec2 u(uniform(rng), uniform(rng));
        u = glm::min(u, Vec2(0x1.fffffep-1f));
        std::optional<Vec3> w = sample(u);
        observed[w ? cell_of(*w) : cells] += 1.0;
    }
    double total = 0.0;
    const double dz = 2.0 / o.theta_res, dphi = 2.0 * M_PI / o.phi_res;
    // Midpoint rule on a sub x sub grid per cell, refined (doubled) until two levels agree to
    // well under one expected sample: sharp lobes need fine grids near their peak only.
    auto cell_integral = [&](int i, int j, int sub) {
        double sum = 0.0;
        for (int a = 0; a < sub; ++a) {
            for (int b = 0; b < sub; ++b) {
                double z = -1.0 + (i + (a + 0.5) / sub) * dz;
                double phi = (j + (b + 0.5) / sub) * dphi;
                double r = std::sqrt(std::max(0.0, 1.0 - z * z));
                Vec3 w(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                       static_cast<float>(z));
                sum += pdf(w);
            }
        }
        return sum * dz * dphi / (static_cast<double>(sub) * sub);
    };
    for (int i = 0; i < o.theta_res; ++i) {
        for (int j = 0; j < o.phi_res; ++j) {
            int sub = o.sub;
            double integral = cell_integral(i, j, sub);
            while (sub < 512) {
                double finer = cell_integral(i, j, 2 * sub);
                sub *= 2;
                double change = std::abs(finer - integral) * o.samples;
                bool converged = change < std::max(0.2, 0.02 * std::sqrt(finer * o.samples));
                integral = finer;
                if (converged) break;
            }
            expected[i * o.phi_res + j] = integral * o.samples;
            total += integral;
        }
    }
    expected[cells] = std::max(0.0, (1.0 - total) * o.samples);

    Chi2Result r;
    r.pdf_integral = total;
    // Pool the cells expecting < 5 into one.
    double pooled_obs = 0.0, pooled_exp = 0.0;
    int used = 0;
    for (int c = 0; c <= cells; ++c) {
        if (expected[c] < 5.0) {
            pooled_obs += observed[c];
            pooled_exp += expected[c];
            continue;
        }
        double d = observed[c] - expected[c];
        r.statistic += d * d / expected[c];
        ++used;
    }
    if (pooled_exp > 0.0 || pooled_obs > 0.0) {
        if (pooled_exp < 1e-12) {
            // Samples where the pdf says none can be: a certain failure.
            r.statistic = pooled_obs > 0.0 ? 1e30 : r.statistic;
        } else {
            double d = pooled_obs - pooled_exp;
            r.statistic += d * d / pooled_exp;
        }
        ++used;
    }
    r.dof = std::max(1, used - 1);
    r.p_value = chi2_p_value(r.statistic, r.dof);
    char line[128];
    for (int i = 0; i < o.theta_res; ++i) {
        for (int j = 0; j < o.phi_res; ++j) {
            int c = i * o.phi_res + j;
            if (observed[c] == 0.0 && expected[c] < 0.5) continue;
            std::snprintf(line, sizeof line, "cell (%d, %d): observed %.0f expected %.1f\n", i, j,
                          observed[c], expected[c]);
            r.table += line;
        }
    }
    std::snprintf(line, sizeof line, "rejected/delta: observed %.0f expected %.1f\n",
                  observed[cells], expected[cells]);
    r.table += line;
    return r;
}

}  // namespace illum::test
