// The Phong shader's passes over a chunk (PixelShader::ShadeChunk, raster/pixel_shader.h),
// included inside PixelShader once per instruction set with
//   SHADELAB_LANES_NAME    the member's name,
//   SHADELAB_LANES_TARGET  its target attribute (empty, SHADELAB_AVX2 or SHADELAB_AVX512).
// Why a body included three times and not one template: GCC lowers a function's vector
// operations for the instruction set of the function they are written in, before inlining, so a
// sixteen-lane compare written in a default-target template became sixteen scalar compares even
// when inlined into an AVX-512 function (three times slower than eight AVX2 lanes). Written in a
// function of the right target, the compares stay in mask registers.
//
// The arithmetic is Illuminate()'s (shade/illumination.cpp), lane by lane: see PixelShader.
    // The fused terms of one lane group (1'.): n.n (a zero normal as 1), v toward the eye
    // unnormalized (on the eye: the view direction), v.v, n.v.
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline FusedView<F4> SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, View)(
        F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        FusedView<F4> v;
        const F4 n2r = nx * nx + ny * ny + nz * nz;
        v.n2 = L::Select(n2r > zero, n2r, one);  // a zero normal stays zero
        v.vx = L::Splat(ortho_V.x), v.vy = L::Splat(ortho_V.y), v.vz = L::Splat(ortho_V.z), v.v2 = one;
        if (!ortho) {
            const F4 dx = L::Splat(eye.x) - px, dy = L::Splat(eye.y) - py, dz = L::Splat(eye.z) - pz;
            const F4 d2 = dx * dx + dy * dy + dz * dz;
            const I4 ok = d2 > zero;
            v.vx = L::Select(ok, dx, v.vx); v.vy = L::Select(ok, dy, v.vy); v.vz = L::Select(ok, dz, v.vz);
            v.v2 = L::Select(ok, d2, one);
        }
        v.nv = nx * v.vx + ny * v.vy + nz * v.vz;
        return v;
    }
    // One light's fused terms of one lane group (2'.): l and f; N.L = (n.l) / sqrt(n2 l2) and the
    // diffuse term added to the colour; with k_s > 0 the specular base
    // V.R = (2 (n.l)(n.v) / n2 - l.v) / sqrt(l2 v2), the three reciprocals from one division.
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline FusedLight<F4> SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Light)(
        const PointLight& l, F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz, const FusedView<F4>& v) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        FusedLight<F4> t;
        F4 lx = L::Splat(l.L_dir.x), ly = L::Splat(l.L_dir.y), lz = L::Splat(l.L_dir.z), l2 = one, f = one;
        I4 reach = one == one;  // a light exactly on the surface lights nothing
        if (!l.directional) {
            lx = L::Splat(l.position.x) - px;
            ly = L::Splat(l.position.y) - py;
            lz = L::Splat(l.position.z) - pz;
            const F4 d2 = lx * lx + ly * ly + lz * lz;
            reach = d2 > zero;
            l2 = L::Select(reach, d2, one);
            if (l.att.enabled) {  // f(d) = min(1, 1/(a0 + a1 d + a2 d^2))
                const F4 dd = L::Select(reach, L::Sqrt(l2), zero);
                const F4 denom = L::Splat(l.att.a0) + dd * (L::Splat(l.att.a1) + dd * L::Splat(l.att.a2));
                f = L::Select(denom <= one, one, one / L::Select(denom <= one, one, denom));
            }
        }
        const F4 nl = nx * lx + ny * ly + nz * lz;
        const F4 a = L::Sqrt(v.n2 * l2);  // |n| |l|
        F4 inv_a, inv_b = zero, inv_n2 = zero;
        if (k_s == 0.0f) {
            inv_a = one / a;
        } else {
            const F4 b = L::Sqrt(l2 * v.v2);  // |l| |v|
            const F4 abn = a * b * v.n2;
            const I4 safe = (abn > L::Splat(kMinReciprocalProduct)) & (abn < L::Splat(kMaxReciprocalProduct));
            const F4 q = one / abn;
            inv_a = b * v.n2 * q;
            inv_b = a * v.n2 * q;
            inv_n2 = a * b * q;
            if (L::Any(~safe)) {
                inv_a = L::Select(safe, inv_a, one / a);
                inv_b = L::Select(safe, inv_b, one / b);
                inv_n2 = L::Select(safe, inv_n2, one / v.n2);
            }
        }
        const F4 NdotL = L::Select(reach, nl * inv_a, zero);
        t.lit = NdotL > zero;  // light behind the surface: no diffuse, no specular
        t.f = f;
        t.Ir = L::Splat(l.I_l.r) * f, t.Ig = L::Splat(l.I_l.g) * f, t.Ib = L::Splat(l.I_l.b) * f;
        const F4 diff = L::Select(t.lit, L::Splat(k_d) * NdotL, zero);
        t.dr = t.Ir * diff * L::Splat(kd_Od.r);
        t.dg = t.Ig * diff * L::Splat(kd_Od.g);
        t.db = t.Ib * diff * L::Splat(kd_Od.b);
        t.base = zero;
        t.visible = t.lit & ~t.lit;
        if (k_s == 0.0f) return t;
        const F4 lv = lx * v.vx + ly * v.vy + lz * v.vz;
        const F4 base = L::Select(reach, (L::Splat(2.0f) * nl * v.nv * inv_n2 - lv) * inv_b, zero);
        t.visible = (base >= L::Splat(min_base)) & (base > zero);
        t.base = L::Select(t.visible, base, zero);
        return t;
    }
    // One lane group of the one-pass path (PixelShader::one_pass: Phong's V.R fused, at most two
    // lights, no specular or an integer exponent by repeated squaring): each lane's colour from
    // its interpolated N and P, in registers. The passes' operations in their order, light by
    // light (ambient, then each light's diffuse and specular added), so the same bits; a light
    // whose specular no lane of the group sees adds nothing (the passes skip it per chunk: every
    // term is +0). The one-pass loop below and the rasterizer's in-place Phong spans
    // (PhongSpanInPlaceAvx512, raster/scan.h) both call it.
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline void SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, AddLight)(
        const PointLight& l, F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz, const FusedView<F4>& v, F4& cr, F4& cg,
        F4& cb) const {
        using L = LaneOps<F4>;
        const FusedLight<F4> t = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Light)(l, nx, ny, nz, px, py, pz, v);  // 2'.
        cr = cr + t.dr, cg = cg + t.dg, cb = cb + t.db;
        // 3., 4. (skipped where no lane of the group has a highlight: every term is 0; with
        // k_s = 0 no lane is `visible`)
        if (L::Any(t.visible & t.lit)) {
            F4 square = t.base, power = L::Splat(1.0f);
            for (unsigned e = unsigned(int_n); e;) {
                if (e & 1u) power *= square;
                e >>= 1u;
                if (e) square *= square;
            }
            const F4 ks = L::Select(t.lit, L::Splat(k_s) * power, L::Splat(0.0f));
            cr = cr + t.Ir * ks * L::Splat(ks_Os.r);
            cg = cg + t.Ig * ks * L::Splat(ks_Os.g);
            cb = cb + t.Ib * ks * L::Splat(ks_Os.b);
        }
    }
    // OneLight (lights.size() == 1, bench-sphere's case) as a template argument, so that the loop
    // chooses it once: with the light loop in the group, a Phong frame took 4-7% longer.
    template <class F4, bool OneLight>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline void SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Group)(
        F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz, F4& out_r, F4& out_g, F4& out_b) const {
        using L = LaneOps<F4>;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        const FusedView<F4> v = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, View)(nx, ny, nz, px, py, pz);  // 1'.
        if constexpr (OneLight) {
            // AddLight's operations written out (the same bits): through AddLight the compiler
            // kept fewer values in registers, and a Phong frame took 3% longer.
            const FusedLight<F4> t = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Light)(lights[0], nx, ny, nz, px, py, pz, v);  // 2'.
            F4 cr = L::Splat(ambient.r) + t.dr, cg = L::Splat(ambient.g) + t.dg, cb = L::Splat(ambient.b) + t.db;
            if (L::Any(t.visible & t.lit)) {  // 3., 4.
                F4 square = t.base, power = one;
                for (unsigned e = unsigned(int_n); e;) {
                    if (e & 1u) power *= square;
                    e >>= 1u;
                    if (e) square *= square;
                }
                const F4 ks = L::Select(t.lit, L::Splat(k_s) * power, zero);
                cr = cr + t.Ir * ks * L::Splat(ks_Os.r);
                cg = cg + t.Ig * ks * L::Splat(ks_Os.g);
                cb = cb + t.Ib * ks * L::Splat(ks_Os.b);
            }
            out_r = cr; out_g = cg; out_b = cb;
        } else {
            F4 cr = L::Splat(ambient.r), cg = L::Splat(ambient.g), cb = L::Splat(ambient.b);
            for (const PointLight& l : lights)
                SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, AddLight)(l, nx, ny, nz, px, py, pz, v, cr, cg, cb);
            out_r = cr; out_g = cg; out_b = cb;
        }
    }
    // The general passes' terms of one lane group (not fused: Blinn's N.H, or more than two
    // lights), shared by the passes below and GeneralGroup. 1.: the renormalized normal u and V
    // toward the eye (Camera::ToEye), N's and V's reciprocals from one division where safe.
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline void SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralView)(
        F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz, F4 u[3], F4 v[3]) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        const F4 len2 = nx * nx + ny * ny + nz * nz;
        const F4 na = L::Sqrt(L::Select(len2 > zero, len2, one));  // |N|
        F4 inv;                                                      // 1 / |N|
        F4 vx = L::Splat(ortho_V.x), vy = L::Splat(ortho_V.y), vz = L::Splat(ortho_V.z);
        if (!ortho) {
            const F4 dx = L::Splat(eye.x) - px, dy = L::Splat(eye.y) - py, dz = L::Splat(eye.z) - pz;
            const F4 d2 = dx * dx + dy * dy + dz * dz;
            const I4 ok = d2 > zero;
            const F4 vb = L::Sqrt(L::Select(ok, d2, one));  // |eye - P|
            // Both reciprocals from one division, 1/|N| = vb/(na vb) and 1/vb = na/(na vb): the
            // divider is the shader's bottleneck (a division of sixteen lanes takes as long as
            // ten multiplications; 8% of the shader). Lanes whose product is far from 1 (near
            // float's denormals or overflow) divide twice; a lane's result depends on that
            // lane alone, so the four-, eight- and sixteen-lane paths agree.
            const F4 nv = na * vb;
            const I4 safe = (nv > L::Splat(kMinReciprocalProduct)) & (nv < L::Splat(kMaxReciprocalProduct));
            const F4 q = one / nv;
            inv = vb * q;
            F4 vinv = na * q;
            if (L::Any(~safe)) {
                inv = L::Select(safe, inv, one / na);
                vinv = L::Select(safe, vinv, one / vb);
            }
            vx = L::Select(ok, dx * vinv, vx); vy = L::Select(ok, dy * vinv, vy); vz = L::Select(ok, dz * vinv, vz);
        } else {
            inv = one / na;
        }
        u[0] = nx * inv; u[1] = ny * inv; u[2] = nz * inv;
        v[0] = vx; v[1] = vy; v[2] = vz;
    }
    // 2.: one light's terms (GeneralLightTerms, raster/pixel_shader.h).
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline GeneralLightTerms<F4> SHADELAB_LANES_CAT(
        SHADELAB_LANES_NAME, GeneralLight)(const PointLight& l, const F4 u[3], F4 px, F4 py, F4 pz, const F4 v[3]) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        GeneralLightTerms<F4> t;
        F4 lx = L::Splat(l.L_dir.x), ly = L::Splat(l.L_dir.y), lz = L::Splat(l.L_dir.z);
        t.f = one;
        if (!l.directional) {
            const F4 dx = L::Splat(l.position.x) - px, dy = L::Splat(l.position.y) - py, dz = L::Splat(l.position.z) - pz;
            const F4 d2 = dx * dx + dy * dy + dz * dz;
            const I4 ok = d2 > zero;
            const F4 d = L::Sqrt(L::Select(ok, d2, one));
            const F4 inv = one / d;
            lx = L::Select(ok, dx * inv, zero);  // a light exactly on the surface lights nothing
            ly = L::Select(ok, dy * inv, zero);
            lz = L::Select(ok, dz * inv, zero);
            if (l.att.enabled) {  // f(d) = min(1, 1/(a0 + a1 d + a2 d^2))
                const F4 dd = L::Select(ok, d, zero);
                const F4 denom = L::Splat(l.att.a0) + dd * (L::Splat(l.att.a1) + dd * L::Splat(l.att.a2));
                t.f = L::Select(denom <= one, one, one / L::Select(denom <= one, one, denom));
            }
        }
        const F4 NdotL = u[0] * lx + u[1] * ly + u[2] * lz;
        t.lit = NdotL > zero;  // light behind the surface: no diffuse, no specular
        t.I[0] = L::Splat(l.I_l.r) * t.f, t.I[1] = L::Splat(l.I_l.g) * t.f, t.I[2] = L::Splat(l.I_l.b) * t.f;
        t.diff = L::Select(t.lit, L::Splat(k_d) * NdotL, zero);
        t.base = zero;
        t.visible = t.lit & ~t.lit;
        if (k_s == 0.0f) return t;
        F4 base;
        if (!blinn) {  // V.R, R = 2 (N.L) N - L
            const F4 two = L::Splat(2.0f);
            const F4 rx = two * NdotL * u[0] - lx, ry = two * NdotL * u[1] - ly, rz = two * NdotL * u[2] - lz;
            base = v[0] * rx + v[1] * ry + v[2] * rz;
        } else {  // N.H, H = (L + V)/|L + V|
            const F4 hx = lx + v[0], hy = ly + v[1], hz = lz + v[2];
            const F4 len2 = hx * hx + hy * hy + hz * hz;
            const I4 ok = len2 > zero;
            base = L::Select(ok, (u[0] * hx + u[1] * hy + u[2] * hz) / L::Sqrt(L::Select(ok, len2, one)), zero);
        }
        t.visible = (base >= L::Splat(min_base)) & (base > zero);
        t.base = L::Select(t.visible, base, zero);
        return t;
    }
    // One lane group of the general passes, in registers, for the rasterizer's in-place Phong
    // spans (raster/scan.h): 1., then per light 2., 3. base^n and 4. the specular term, in the
    // passes' order, so the same bits (a light whose specular no lane of the group sees adds
    // nothing, as the passes skip it per chunk).
    template <class F4>
    SHADELAB_LANES_TARGET __attribute__((always_inline)) inline void SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralGroup)(
        F4 nx, F4 ny, F4 nz, F4 px, F4 py, F4 pz, F4& out_r, F4& out_g, F4& out_b) const {
        using L = LaneOps<F4>;
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        F4 u[3], v[3];
        SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralView)(nx, ny, nz, px, py, pz, u, v);  // 1.
        F4 cr = L::Splat(ambient.r), cg = L::Splat(ambient.g), cb = L::Splat(ambient.b);
        for (const PointLight& l : lights) {
            const GeneralLightTerms<F4> t = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralLight)(l, u, px, py, pz, v);  // 2.
            cr = cr + t.I[0] * t.diff * L::Splat(kd_Od.r);
            cg = cg + t.I[1] * t.diff * L::Splat(kd_Od.g);
            cb = cb + t.I[2] * t.diff * L::Splat(kd_Od.b);
            if (k_s == 0.0f) continue;
            if (int_n > 0 && !L::Any(t.visible & t.lit)) continue;  // every term of the group is 0
            F4 square = t.base, power = one;  // 3. base^n by repeated squaring (n = 0: 1)
            for (unsigned e = unsigned(int_n); e;) {
                if (e & 1u) power *= square;
                e >>= 1u;
                if (e) square *= square;
            }
            const F4 ks = L::Select(t.lit, L::Splat(k_s) * power, zero);  // 4.
            cr = cr + t.I[0] * ks * L::Splat(ks_Os.r);
            cg = cg + t.I[1] * ks * L::Splat(ks_Os.g);
            cb = cb + t.I[2] * ks * L::Splat(ks_Os.b);
        }
        out_r = cr; out_g = cg; out_b = cb;
    }
    template <class F4>  // the lane type: F4, F8 or F16
    SHADELAB_LANES_TARGET void SHADELAB_LANES_NAME(int lanes, const Input& in, float* Nux, float* Nuy, float* Nuz,
                                                   float* r, float* g, float* b, float* rgb) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        constexpr int W = int(sizeof(F4) / sizeof(float));
        const F4 one = L::Splat(1.0f), zero = L::Splat(0.0f);
        float nu_scratch[3][kChunk];  // the general passes' unit normals when the caller does not want them
        if (!Nux && !fused) { Nux = nu_scratch[0]; Nuy = nu_scratch[1]; Nuz = nu_scratch[2]; }
        float Vx[kChunk], Vy[kChunk], Vz[kChunk];
        // Fused (Phong's V.R, at most two lights; PixelShader::fused): N, V and L are not
        // normalized one by one. With n = N, v = eye - P, l = light - P as interpolated and
        // n2 = n.n, l2 = l.l, v2 = v.v:
        //   N.L = (n.l) / sqrt(n2 l2)          V.R = 2 (N.L)(N.V) - L.V = (2 (n.l)(n.v) / n2 - l.v) / sqrt(l2 v2)
        // two square roots a pixel and a light, and the three reciprocals from one division of
        // their product (as below for N and V; lanes far from 1 divide three times). The general
        // passes take three square roots and two divisions a pixel and a light.
        // Fused, no specular or an integer exponent, no unit normals wanted (bench-sphere's
        // case): the passes below in one, group by group, every value in registers (the passes
        // keep a dozen arrays of the chunk in memory between them). The same operations in the
        // same order, lane by lane: the same bits.
        if (one_pass && !Nux) {
            const bool one_light = lights.size() == 1;
            for (int j = 0; j < lanes; j += W) {
                const F4 nx = L::Load(in.attr[0] + j), ny = L::Load(in.attr[1] + j), nz = L::Load(in.attr[2] + j);
                const F4 px = L::Load(in.attr[3] + j), py = L::Load(in.attr[4] + j), pz = L::Load(in.attr[5] + j);
                F4 cr, cg, cb;
                if (one_light) SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Group)<F4, true>(nx, ny, nz, px, py, pz, cr, cg, cb);
                else SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Group)<F4, false>(nx, ny, nz, px, py, pz, cr, cg, cb);
                L::Store(r + j, cr); L::Store(g + j, cg); L::Store(b + j, cb);
                if (rgb) InterleaveRGB(cr, cg, cb, rgb + 3 * j);  // 5.
            }
            return;
        }
        float N2[kChunk], NV[kChunk], V2[kChunk];
        if (fused) {
            // 1'. n2, v (unnormalized; on the eye: the view direction), v2, n.v; ambient.
            for (int j = 0; j < lanes; j += W) {
                const F4 nx = L::Load(in.attr[0] + j), ny = L::Load(in.attr[1] + j), nz = L::Load(in.attr[2] + j);
                const FusedView<F4> v = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, View)(
                    nx, ny, nz, L::Load(in.attr[3] + j), L::Load(in.attr[4] + j), L::Load(in.attr[5] + j));
                L::Store(N2 + j, v.n2); L::Store(V2 + j, v.v2); L::Store(NV + j, v.nv);
                L::Store(Vx + j, v.vx); L::Store(Vy + j, v.vy); L::Store(Vz + j, v.vz);
                L::Store(r + j, L::Splat(ambient.r)); L::Store(g + j, L::Splat(ambient.g)); L::Store(b + j, L::Splat(ambient.b));
                if (Nux) {  // the unit normals, when asked for (the trace shows them)
                    const F4 inv = one / L::Sqrt(v.n2);
                    L::Store(Nux + j, nx * inv); L::Store(Nuy + j, ny * inv); L::Store(Nuz + j, nz * inv);
                }
            }
        } else {
            // 1. The renormalized interpolated normal; V toward the eye (Camera::ToEye); ambient.
            for (int j = 0; j < lanes; j += W) {
                F4 u[3], v[3];
                SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralView)(
                    L::Load(in.attr[0] + j), L::Load(in.attr[1] + j), L::Load(in.attr[2] + j), L::Load(in.attr[3] + j),
                    L::Load(in.attr[4] + j), L::Load(in.attr[5] + j), u, v);
                L::Store(Nux + j, u[0]); L::Store(Nuy + j, u[1]); L::Store(Nuz + j, u[2]);
                L::Store(Vx + j, v[0]); L::Store(Vy + j, v[1]); L::Store(Vz + j, v[2]);
                L::Store(r + j, L::Splat(ambient.r)); L::Store(g + j, L::Splat(ambient.g)); L::Store(b + j, L::Splat(ambient.b));
            }
        }
        for (const PointLight& l : lights) {
            float Fa[kChunk], Base[kChunk], Lit[kChunk];
            I4 highlight = I4{} != I4{};  // some lit lane has a positive specular base
            // 2'. Fused: l, f; N.L and the diffuse term; the specular base V.R.
            for (int j = 0; fused && j < lanes; j += W) {
                FusedView<F4> v;
                v.n2 = L::Load(N2 + j), v.v2 = L::Load(V2 + j), v.nv = L::Load(NV + j);
                v.vx = L::Load(Vx + j), v.vy = L::Load(Vy + j), v.vz = L::Load(Vz + j);
                const FusedLight<F4> t = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, Light)(
                    l, L::Load(in.attr[0] + j), L::Load(in.attr[1] + j), L::Load(in.attr[2] + j),
                    L::Load(in.attr[3] + j), L::Load(in.attr[4] + j), L::Load(in.attr[5] + j), v);
                L::Store(r + j, L::Load(r + j) + t.dr);
                L::Store(g + j, L::Load(g + j) + t.dg);
                L::Store(b + j, L::Load(b + j) + t.db);
                if (k_s == 0.0f) continue;
                L::Store(Base + j, t.base);
                L::Store(Fa + j, t.f);
                L::Store(Lit + j, L::Select(t.lit, one, zero));
                highlight |= t.visible & t.lit;
            }
            // 2. L and the attenuation f; N.L and the diffuse term; the specular base.
            for (int j = 0; !fused && j < lanes; j += W) {
                const F4 u[3] = {L::Load(Nux + j), L::Load(Nuy + j), L::Load(Nuz + j)};
                const F4 v[3] = {L::Load(Vx + j), L::Load(Vy + j), L::Load(Vz + j)};
                const GeneralLightTerms<F4> t = SHADELAB_LANES_CAT(SHADELAB_LANES_NAME, GeneralLight)(
                    l, u, L::Load(in.attr[3] + j), L::Load(in.attr[4] + j), L::Load(in.attr[5] + j), v);
                L::Store(r + j, L::Load(r + j) + t.I[0] * t.diff * L::Splat(kd_Od.r));
                L::Store(g + j, L::Load(g + j) + t.I[1] * t.diff * L::Splat(kd_Od.g));
                L::Store(b + j, L::Load(b + j) + t.I[2] * t.diff * L::Splat(kd_Od.b));
                if (k_s == 0.0f) continue;
                L::Store(Base + j, t.base);
                L::Store(Fa + j, t.f);
                L::Store(Lit + j, L::Select(t.lit, one, zero));
                highlight |= t.visible & t.lit;
            }
            if (k_s == 0.0f) continue;
            // No highlight in the chunk: every specular term is 0 (for n >= 1; 0^0 = 1), so
            // adding them would change nothing.
            if (int_n > 0 && !L::Any(highlight)) continue;
            // 3. base^n by repeated squaring, every group of the chunk at each step (in
            // registers: G independent chains).
            constexpr int G = kChunk / W;
            F4 power[G], square[G];
            for (int k = 0; k < G; ++k) {
                square[k] = k * W < lanes ? L::Load(Base + k * W) : zero;
                power[k] = one;
            }
            for (unsigned e = unsigned(int_n); e;) {  // (no square beyond base^n: it could be subnormal)
                if (e & 1u)
                    for (int k = 0; k < G; ++k) power[k] *= square[k];
                e >>= 1u;
                if (e)
                    for (int k = 0; k < G; ++k) square[k] *= square[k];
            }
            float Spec[kChunk];
            for (int k = 0; k < G; ++k)
                if (k * W < lanes) L::Store(Spec + k * W, power[k]);
            // 4. The specular term.
            for (int j = 0; j < lanes; j += W) {
                const F4 f = L::Load(Fa + j);
                const F4 Ir = L::Splat(l.I_l.r) * f, Ig = L::Splat(l.I_l.g) * f, Ib = L::Splat(l.I_l.b) * f;
                const F4 ks = L::Select(L::Load(Lit + j) > zero, L::Splat(k_s) * L::Load(Spec + j), zero);
                L::Store(r + j, L::Load(r + j) + Ir * ks * L::Splat(ks_Os.r));
                L::Store(g + j, L::Load(g + j) + Ig * ks * L::Splat(ks_Os.g));
                L::Store(b + j, L::Load(b + j) + Ib * ks * L::Splat(ks_Os.b));
            }
        }
        // 5. The colours interleaved as a row of Colors (r g b r g b ...), when asked for.
        if (rgb)
            for (int j = 0; j < lanes; j += W) InterleaveRGB(L::Load(r + j), L::Load(g + j), L::Load(b + j), rgb + 3 * j);
    }
