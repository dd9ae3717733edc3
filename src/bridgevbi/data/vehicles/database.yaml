# Vehicle database of bridgevbi: TVDUM models M1-M7 (Li et al. 2018, J. Aerosp. Eng. 31(4), Table 1 /
# Fig. 3) and the six-axle DIVINE tractor semi-trailer with steel leaf / air suspension (seed paper 002,
# Table 2, after Fu & Cebon 2002).  Every value is explained in SOURCES.md next to this file.
#
# car, van and heavy_truck: the light car, light truck and heavy truck of Zhou & Chen (2014, seed
# 001), Tables 4-5; the *_3d entries are their spatial versions (left and right wheels, roll).
# tare_weight / legal_weight [N]: each class's empty and legal (fully loaded) gross weight, the bounds of
# the traffic sampler's default per-class weight distribution (bridgevbi.traffic.sampler).
#
# Conventions: per-axle values are the sum over both wheel stations of the axle (the spatial
# models give each side half, rigid_truck_3d / tractor_semitrailer_3d).
# axle_loads are static tyre forces [N] = Fig. 3 axle weight [kg] x 9.81; the builders derive the body
# masses and centres of mass from them, so the gross weight is exactly the sum of the Fig. 3 weights.
# Do not edit by hand without re-running tests/test_vehicle_database.py (frequency bands).
schema_version: 1
units: {length: m, mass: kg, force: N, stiffness: N/m, damping: N s/m, inertia: kg m^2}
vehicles:
  M1:
    description: "two-axle vehicle model (TVDUM Table 1 V1-V5), geometry and axle-load split of V4 (medium truck)"
    class: truck
    axles: 2
    tare_weight: 68670.0   # [N] 7000 kg: empty (tare) gross weight
    legal_weight: 176580.0   # [N] 18000 kg: legal (fully loaded) gross weight
    model: rigid_truck
    parameters:
      axle_spacings: [3.75]   # [m] Fig. 3 V4
      axle_loads:
        - 19570.95     # 1995 kg (Fig. 3 V4)
        - 98100.0      # 10000 kg (Fig. 3 V4)
      axle_masses: [400.0, 800.0]   # [kg] unsprung, per axle
      suspension_stiffness: [313000.0, 1810000.0]   # [N/m] per axle
      suspension_damping: [4500.0, 25800.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0]   # [N s/m] per axle
      pitch_radius_of_gyration: 1.5   # [m]
    sources:
      tare_weight: >-
        Assumption: kerb mass of a Chinese 4x2 medium truck of 18 t maximum mass (typically 6-8 t; TVDUM's own V4 weighs 12 t, 67 % of the legal weight).
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: two-axle goods vehicle 18 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V4: 3750 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V4: 1995, 10000 kg x 9.81 m/s^2 (GVW 11995 kg = 117.67 kN).
      axle_masses: >-
        Assumption: steer axle 400 kg (2 t medium-truck front axle), driven axle with duals 800 kg (usual
        heavy-vehicle values: about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, rear duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.
      pitch_radius_of_gyration: >-
        Assumption: 0.4 x wheelbase 3.75 m (body ~1.4 wheelbases long as a uniform slender body,
        L/sqrt(12)).

  M2:
    description: "three-axle truck model (TVDUM Table 1 V6-V8), geometry and axle-load split of V6"
    class: truck
    axles: 3
    tare_weight: 98100.0   # [N] 10000 kg: empty (tare) gross weight
    legal_weight: 245250.0   # [N] 25000 kg: legal (fully loaded) gross weight
    model: rigid_truck
    parameters:
      axle_spacings: [3.75, 1.3]   # [m] Fig. 3 V6
      axle_loads:
        - 36787.5      # 3750 kg (Fig. 3 V6)
        - 53955.0      # 5500 kg (Fig. 3 V6)
        - 40221.0      # 4100 kg (Fig. 3 V6)
      axle_masses: [450.0, 800.0, 800.0]   # [kg] unsprung, per axle
      suspension_stiffness: [647000.0, 922000.0, 647000.0]   # [N/m] per axle
      suspension_damping: [9200.0, 13200.0, 9200.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0]   # [N s/m] per axle
      pitch_radius_of_gyration: 2.0   # [m]
    sources:
      tare_weight: >-
        Assumption: kerb mass of a three-axle (6x2/6x4) rigid truck, typically 9-12 t.
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: three-axle goods vehicle 25 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V6: 3750, 1300 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V6: 3750, 5500, 4100 kg x 9.81 m/s^2 (GVW 13350 kg = 130.96 kN).
      axle_masses: >-
        Assumption: steer axle 450 kg, tandem axles with duals 800 kg each (usual heavy-vehicle values:
        about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, tandem duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.
      pitch_radius_of_gyration: >-
        Assumption: 0.4 x front-to-rear axle distance 5.05 m (uniform slender body, as M1).

  M3:
    description: "four-axle truck model (TVDUM Table 1 V9): twin steer axles + rear tandem"
    class: truck
    axles: 4
    tare_weight: 122625.0   # [N] 12500 kg: empty (tare) gross weight
    legal_weight: 304110.0   # [N] 31000 kg: legal (fully loaded) gross weight
    model: rigid_truck
    parameters:
      axle_spacings: [1.9, 4.5, 1.35]   # [m] Fig. 3 V9
      axle_loads:
        - 63666.9      # 6490 kg (Fig. 3 V9)
        - 63666.9      # 6490 kg (Fig. 3 V9)
        - 88290.0      # 9000 kg (Fig. 3 V9)
        - 88290.0      # 9000 kg (Fig. 3 V9)
      axle_masses: [550.0, 550.0, 850.0, 850.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1170000.0, 1170000.0, 1600000.0, 1600000.0]   # [N/m] per axle
      suspension_damping: [16700.0, 16700.0, 22800.0, 22800.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 1750000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 4000.0, 8000.0, 8000.0]   # [N s/m] per axle
      pitch_radius_of_gyration: 3.0   # [m]
    sources:
      tare_weight: >-
        Assumption: kerb mass of an 8x4 twin-steer rigid truck, typically 11-14 t.
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: four-axle (twin-steer) goods vehicle 31 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V9: 1900, 4500, 1350 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V9: 6490, 6490, 9000, 9000 kg x 9.81 m/s^2 (GVW 30980 kg = 303.91 kN).
      axle_masses: >-
        Assumption: steer axles 550 kg each, tandem axles with duals 850 kg each (usual heavy-vehicle
        values: about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: two steer axles with singles, tandem duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.
      pitch_radius_of_gyration: >-
        Assumption: 0.4 x front-to-rear axle distance 7.75 m = 3.1, taken as 3.0 m (uniform slender body).

  M4:
    description: "three-axle trailer truck model (TVDUM Table 1 V10): 2-axle tractor + 1-axle semi-trailer"
    class: trailer_truck
    axles: 3
    tare_weight: 117720.0   # [N] 12000 kg: empty (tare) gross weight
    legal_weight: 264870.0   # [N] 27000 kg: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.6, 9.9]   # [m] Fig. 3 V10
      axle_loads:
        - 64647.9      # 6590 kg (Fig. 3 V10)
        - 111834.0     # 11400 kg (Fig. 3 V10)
        - 97119.0      # 9900 kg (Fig. 3 V10)
      tractor_axles: 2
      kingpin_position: 3.0   # [m] behind the front axle
      tractor_body_mass: 6500.0   # [kg] sprung
      tractor_radius_of_gyration: 1.4   # [m]
      trailer_radius_of_gyration: 3.8   # [m]
      axle_masses: [600.0, 1100.0, 750.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1180000.0, 2020000.0, 1800000.0]   # [N/m] per axle
      suspension_damping: [16800.0, 28800.0, 25700.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 4x2 tractor (~7 t) + single-axle semi-trailer (~5 t).
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: three-axle combination 27 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V10: 3600, 9900 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V10: 6590, 11400, 9900 kg x 9.81 m/s^2 (GVW 27890 kg = 273.60 kN).
      tractor_axles: >-
        Fig. 3 V10: the 9900 mm spacing after axle 2 is the tractor-to-trailer gap (tractor: first 2 axles;
        Table 1: trailer truck).
      kingpin_position: >-
        Assumption: kingpin 0.60 m ahead of the drive axle (usual fifth-wheel lead 0.3-0.6 m; the upper end
        keeps the tractor body centre of mass realistic, see tractor_body_mass).
      tractor_body_mass: >-
        Assumption: 6.5 t sprung 4x2 tractor (tare ~8 t less ~1.7 t of axles). Statics then give a kingpin
        load of 96 kN and the tractor body centre of mass 1.19 m behind the steer axle.
      tractor_radius_of_gyration: >-
        Assumption: 1.4 m, about 0.25 x the ~6 m tractor body length (SOURCES.md section 3).
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 13.2 m.
      axle_masses: >-
        Assumption: steer axle 600 kg, drive axle with duals 1100 kg, semi-trailer axles with duals 750 kg
        (usual heavy-vehicle values: about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, all other axles duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  M5:
    description: "four-axle trailer truck model (TVDUM Table 1 V11): 2-axle tractor + tandem semi-trailer"
    class: trailer_truck
    axles: 4
    tare_weight: 137340.0   # [N] 14000 kg: empty (tare) gross weight
    legal_weight: 353160.0   # [N] 36000 kg: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.75, 8.6, 1.3]   # [m] Fig. 3 V11
      axle_loads:
        - 63765.0      # 6500 kg (Fig. 3 V11)
        - 112815.0     # 11500 kg (Fig. 3 V11)
        - 87995.7      # 8970 kg (Fig. 3 V11)
        - 87995.7      # 8970 kg (Fig. 3 V11)
      tractor_axles: 2
      kingpin_position: 3.15   # [m] behind the front axle
      tractor_body_mass: 6500.0   # [kg] sprung
      tractor_radius_of_gyration: 1.4   # [m]
      trailer_radius_of_gyration: 3.8   # [m]
      axle_masses: [600.0, 1100.0, 750.0, 750.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1160000.0, 2040000.0, 1610000.0, 1610000.0]   # [N/m] per axle
      suspension_damping: [16500.0, 29100.0, 23000.0, 23000.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 4x2 tractor (~7.5 t) + tandem semi-trailer (~6.5 t).
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: four-axle combination 36 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V11: 3750, 8600, 1300 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V11: 6500, 11500, 8970, 8970 kg x 9.81 m/s^2 (GVW 35940 kg = 352.57 kN).
      tractor_axles: >-
        Fig. 3 V11: the 8600 mm spacing after axle 2 is the tractor-to-trailer gap (tractor: first 2 axles;
        Table 1: trailer truck).
      kingpin_position: >-
        Assumption: kingpin 0.60 m ahead of the drive axle (usual fifth-wheel lead 0.3-0.6 m; the upper end
        keeps the tractor body centre of mass realistic, see tractor_body_mass).
      tractor_body_mass: >-
        Assumption: 6.5 t sprung 4x2 tractor (tare ~8 t less ~1.7 t of axles). Statics then give a kingpin
        load of 96 kN and the tractor body centre of mass 1.25 m behind the steer axle.
      tractor_radius_of_gyration: >-
        Assumption: 1.4 m, about 0.25 x the ~6 m tractor body length (SOURCES.md section 3).
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 13.2 m.
      axle_masses: >-
        Assumption: steer axle 600 kg, drive axle with duals 1100 kg, semi-trailer axles with duals 750 kg
        (usual heavy-vehicle values: about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, all other axles duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  M6:
    description: "five-axle trailer truck model (TVDUM Table 1 V12): 2-axle tractor + tridem semi-trailer"
    class: trailer_truck
    axles: 5
    tare_weight: 147150.0   # [N] 15000 kg: empty (tare) gross weight
    legal_weight: 421830.0   # [N] 43000 kg: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.6, 6.8, 1.31, 1.31]   # [m] Fig. 3 V12
      axle_loads:
        - 64647.9      # 6590 kg (Fig. 3 V12)
        - 111834.0     # 11400 kg (Fig. 3 V12)
        - 74556.0      # 7600 kg (Fig. 3 V12)
        - 74556.0      # 7600 kg (Fig. 3 V12)
        - 74556.0      # 7600 kg (Fig. 3 V12)
      tractor_axles: 2
      kingpin_position: 3.0   # [m] behind the front axle
      tractor_body_mass: 6500.0   # [kg] sprung
      tractor_radius_of_gyration: 1.4   # [m]
      trailer_radius_of_gyration: 3.7   # [m]
      axle_masses: [600.0, 1100.0, 750.0, 750.0, 750.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1180000.0, 2020000.0, 1340000.0, 1340000.0, 1340000.0]   # [N/m] per axle
      suspension_damping: [16800.0, 28800.0, 19200.0, 19200.0, 19200.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 4x2 tractor (~7.5 t) + tridem semi-trailer (~7.5 t).
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: five-axle combination 43 000 kg.
      axle_spacings: >-
        TVDUM Fig. 3, V12: 3600, 6800, 1310, 1310 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V12: 6590, 11400, 7600, 7600, 7600 kg x 9.81 m/s^2 (GVW 40790 kg = 400.15 kN).
      tractor_axles: >-
        Fig. 3 V12: the 6800 mm spacing after axle 2 is the tractor-to-trailer gap (tractor: first 2 axles;
        Table 1: trailer truck).
      kingpin_position: >-
        Assumption: kingpin 0.60 m ahead of the drive axle (usual fifth-wheel lead 0.3-0.6 m; the upper end
        keeps the tractor body centre of mass realistic, see tractor_body_mass).
      tractor_body_mass: >-
        Assumption: 6.5 t sprung 4x2 tractor (tare ~8 t less ~1.7 t of axles). Statics then give a kingpin
        load of 96 kN and the tractor body centre of mass 1.19 m behind the steer axle.
      tractor_radius_of_gyration: >-
        Assumption: 1.4 m, about 0.25 x the ~6 m tractor body length (SOURCES.md section 3).
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 12.7 m.
      axle_masses: >-
        Assumption: steer axle 600 kg, drive axle with duals 1100 kg, semi-trailer axles with duals 750 kg
        (usual heavy-vehicle values: about 400-700 kg steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, all other axles duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  M7:
    description: "six-axle trailer truck model (TVDUM Table 1 V13): 3-axle tractor + tridem semi-trailer"
    class: trailer_truck
    axles: 6
    tare_weight: 161865.0   # [N] 16500 kg: empty (tare) gross weight
    legal_weight: 480690.0   # [N] 49000 kg: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.3, 1.3, 6.8, 1.31, 1.31]   # [m] Fig. 3 V13
      axle_loads:
        - 64647.9      # 6590 kg (Fig. 3 V13)
        - 64647.9      # 6590 kg (Fig. 3 V13)
        - 111834.0     # 11400 kg (Fig. 3 V13)
        - 74556.0      # 7600 kg (Fig. 3 V13)
        - 74556.0      # 7600 kg (Fig. 3 V13)
        - 74556.0      # 7600 kg (Fig. 3 V13)
      tractor_axles: 3
      kingpin_position: 4.1   # [m] behind the front axle
      tractor_body_mass: 7500.0   # [kg] sprung
      tractor_radius_of_gyration: 1.5   # [m]
      trailer_radius_of_gyration: 3.6   # [m]
      axle_masses: [600.0, 900.0, 1100.0, 750.0, 750.0, 750.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1180000.0, 1120000.0, 2020000.0, 1340000.0, 1340000.0, 1340000.0]   # [N/m] per axle
      suspension_damping: [16800.0, 16000.0, 28800.0, 19200.0, 19200.0, 19200.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 6x4 tractor (~9 t) + tridem semi-trailer (~7.5 t).
      legal_weight: >-
        Chinese Ministry of Transport, 'Regulations on the administration of over-limit transport vehicles on highways' (Order 2016 No. 62), Art. 3, the gross-mass limits of GB 1589-2016: combination of six or more axles 49 000 kg (46 000 kg with a single drive axle; the M7 tractor has a tandem).
      axle_spacings: >-
        TVDUM Fig. 3, V13: 3300, 1300, 6800, 1310, 1310 mm (reading in SOURCES.md).
      axle_loads: >-
        TVDUM Fig. 3, V13: 6590, 6590, 11400, 7600, 7600, 7600 kg x 9.81 m/s^2 (GVW 47380 kg = 464.80 kN).
      tractor_axles: >-
        Fig. 3 V13: the 6800 mm spacing after axle 3 is the tractor-to-trailer gap (tractor: first 3 axles;
        Table 1: trailer truck).
      kingpin_position: >-
        Assumption: kingpin 0.50 m ahead of the last tractor axle, about the load centre of the 6590/11400
        kg axle pair (0.48 m ahead of axle 3).
      tractor_body_mass: >-
        Assumption: 7.5 t sprung three-axle tractor (tare ~10 t less ~2.6 t of axles). Statics then give a
        kingpin load of 142 kN and the tractor body centre of mass 0.91 m behind the front axle.
      tractor_radius_of_gyration: >-
        Assumption: 1.5 m, about 0.25 x the ~6.5 m body of the three-axle tractor (SOURCES.md section 3).
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 12.6 m.
      axle_masses: >-
        Assumption: steer axle 600 kg, drive axle with duals 1100 kg, the lightly loaded 6590 kg second axle
        (duals) 900 kg, semi-trailer axles with duals 750 kg (usual heavy-vehicle values: about 400-700 kg
        steer, 700-1300 kg dual-tyred axles).
      suspension_stiffness: >-
        Assumption (steel leaf springs, SOURCES.md section 3): ks = sprung share of the axle load / 50 mm
        static spring deflection, to 3 significant figures (the reconstructed DIVINE Table 2 springs run at
        36-110 mm).
      suspension_damping: >-
        Assumption (SOURCES.md section 3): equivalent viscous damping of leaf-spring friction, c = 2 x 0.10
        x sqrt(ks m_s) per axle, to 0.1 kN s/m; 5-8 % of critical in the body modes (computed).
      tyre_stiffness: >-
        Per axle, both wheel stations summed (planar model). 0.875 MN/m per truck tyre: the DIVINE Table 2
        steer tyre (printed '8.75 MN/m', read 0.875 MN/m, SOURCES.md section 4), also the 875 kN/m front
        tyre of the Wang & Huang (1992) HS20-44 model used by Cai & Chen (2004) and Deng & Cai (2010). Two
        single tyres 1.75 MN/m, two dual sets 3.5 MN/m. Here: steer singles, all other axles duals.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  # Spatial versions of M1-M7 with TVDUM's DOF sets (4 n_z + 4 for one body, 4 n_z + 7 for a
  # tractor-semitrailer): each its planar entry's parameters (spatial_of) plus a track, roll
  # inertias and lateral springs. TVDUM gives none of these values (it refers to Liu 2014, Han et al.
  # 2013, Zhang 2014); they are taken from Zhou & Chen's (2014) heavy truck, see sources.
  M1_3d:
    spatial_of: M1
    description: "spatial M1 (TVDUM's 12 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M1's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: rigid_truck_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck bodies
      lateral_suspension_stiffness: [234750.0, 1357500.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [4500.0, 25800.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M1's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M1's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M1's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M1's tyre_damping.
  M2_3d:
    spatial_of: M2
    description: "spatial M2 (TVDUM's 16 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M2's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: rigid_truck_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck bodies
      lateral_suspension_stiffness: [485250.0, 691500.0, 485250.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [9200.0, 13200.0, 9200.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M2's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M2's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M2's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M2's tyre_damping.
  M3_3d:
    spatial_of: M3
    description: "spatial M3 (TVDUM's 20 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M3's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: rigid_truck_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck bodies
      lateral_suspension_stiffness: [877500.0, 877500.0, 1200000.0, 1200000.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [16700.0, 16700.0, 22800.0, 22800.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 583333.3, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 4000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M3's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M3's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M3's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M3's tyre_damping.
  M4_3d:
    spatial_of: M4
    description: "spatial M4 (TVDUM's 19 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M4's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: tractor_semitrailer_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      tractor_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck tractor
      trailer_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck trailer
      lateral_suspension_stiffness: [885000.0, 1515000.0, 1350000.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [16800.0, 28800.0, 25700.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      tractor_roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      trailer_roll_radius_of_gyration: >-
        As tractor_roll_radius_of_gyration.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M4's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M4's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M4's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M4's tyre_damping.
  M5_3d:
    spatial_of: M5
    description: "spatial M5 (TVDUM's 23 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M5's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: tractor_semitrailer_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      tractor_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck tractor
      trailer_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck trailer
      lateral_suspension_stiffness: [870000.0, 1530000.0, 1207500.0, 1207500.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [16500.0, 29100.0, 23000.0, 23000.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      tractor_roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      trailer_roll_radius_of_gyration: >-
        As tractor_roll_radius_of_gyration.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M5's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M5's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M5's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M5's tyre_damping.
  M6_3d:
    spatial_of: M6
    description: "spatial M6 (TVDUM's 27 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M6's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: tractor_semitrailer_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      tractor_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck tractor
      trailer_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck trailer
      lateral_suspension_stiffness: [885000.0, 1515000.0, 1005000.0, 1005000.0, 1005000.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [16800.0, 28800.0, 19200.0, 19200.0, 19200.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7, 1166666.7, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      tractor_roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      trailer_roll_radius_of_gyration: >-
        As tractor_roll_radius_of_gyration.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M6's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M6's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M6's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M6's tyre_damping.
  M7_3d:
    spatial_of: M7
    description: "spatial M7 (TVDUM's 31 DOFs: bounce, pitch, roll and lateral of each body, vertical and lateral of each wheel), M7's parameters with Zhou & Chen (2014) heavy-truck track, roll inertia and lateral-spring ratios"
    model: tractor_semitrailer_3d
    parameters:
      track_width: 2.2   # [m] ZC14 Table 5 heavy truck (W1 = 1.10 m)
      tractor_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck tractor
      trailer_roll_radius_of_gyration: 1.27   # [m] ZC14 Table 4 heavy truck trailer
      lateral_suspension_stiffness: [885000.0, 840000.0, 1515000.0, 1005000.0, 1005000.0, 1005000.0]   # [N/m] 0.75 x suspension_stiffness
      lateral_suspension_damping: [16800.0, 16000.0, 28800.0, 19200.0, 19200.0, 19200.0]   # [N s/m] = suspension_damping
      lateral_tyre_stiffness: [583333.3, 1166666.7, 1166666.7, 1166666.7, 1166666.7, 1166666.7]   # [N/m] tyre_stiffness / 3
      lateral_tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] = tyre_damping
    sources:
      track_width: >-
        Assumption (TVDUM gives no track): Zhou & Chen (2014) Table 5, heavy truck, W1 = 1.10 m from the
        centre line to each wheel, a 2.2 m track, within the 1.8-2.1 m of heavy-vehicle axles plus tyres.
      tractor_roll_radius_of_gyration: >-
        Assumption (TVDUM gives no roll inertia): Zhou & Chen (2014) Table 4, heavy truck, roll inertia over
        mass of both bodies, sqrt(6300 / 3930) = 1.266 m and sqrt(25447 / 15700) = 1.273 m, taken as 1.27 m.
      trailer_roll_radius_of_gyration: >-
        As tractor_roll_radius_of_gyration.
      lateral_suspension_stiffness: >-
        Assumption (TVDUM gives no lateral springs): the ratio of Zhou & Chen's (2014) Table 4, where every
        upper lateral spring is 0.75 x the upper vertical one (280 000 -> 210 000 N/m, ...), applied to
        M7's suspension_stiffness.
      lateral_suspension_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one upper damping for both directions; here
        M7's suspension_damping.
      lateral_tyre_stiffness: >-
        Assumption: the ratio of Zhou & Chen's (2014) Table 4, where every lower lateral spring is about
        1/3 of the lower vertical one (1 730 000 -> 577 000 N/m, ...), applied to M7's tyre_stiffness.
      lateral_tyre_damping: >-
        Assumption: Zhou & Chen (2014) Table 4 give one lower damping for both directions; here
        M7's tyre_damping.
  DIVINE_steel:
    description: "six-axle tractor semi-trailer of the DIVINE bridge tests, GVW 425 kN, steel leaf suspension (seed 002 Table 2 after Fu & Cebon 2002)"
    class: trailer_truck
    axles: 6
    tare_weight: 156960.0   # [N] 16000 kg: empty (tare) gross weight
    legal_weight: 425000.0   # [N] 425 kN: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.8, 1.3, 7.1, 1.31, 1.31]   # [m] assumption (see sources)
      axle_loads:
        - 60000.0      # 60.000 kN = 6116.2 kg, steer 6.0 t share
        - 82500.0      # 82.500 kN = 8409.8 kg, drive tandem 16.5 t share
        - 82500.0      # 82.500 kN = 8409.8 kg, drive tandem 16.5 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
      tractor_axles: 3
      kingpin_position: 4.2   # [m] behind the front axle
      tractor_body_mass: 7000.0   # [kg] sprung
      tractor_radius_of_gyration: 1.4   # [m]
      trailer_radius_of_gyration: 3.8   # [m]
      axle_masses: [480.0, 800.0, 800.0, 800.0, 800.0, 800.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1250000.0, 2000000.0, 2000000.0, 1880000.0, 1880000.0, 1880000.0]   # [N/m] per axle
      suspension_damping: [13200.0, 13200.0, 13200.0, 13200.0, 13200.0, 13200.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 6x4 prime mover (~9 t) + tri-axle semi-trailer (~7 t).
      legal_weight: >-
        Seed 002: the test vehicle's GVW 425 kN, the Australian general mass limit of a six-axle semi-trailer (steer 6 t + tandem 16.5 t + tridem 20 t = 42.5 t).
      axle_spacings: >-
        Assumption (the seed paper takes the geometry from the DIVINE report but does not print it):
        Australian six-axle semi-trailer (prime mover 6x4 + tri-axle trailer) - steer to first drive axle
        3.80 m, tandem spread 1.30 m, drive to first trailer axle 7.10 m, tridem spread 1.31 m (overall axle
        spread 14.82 m).
      axle_loads: >-
        Seed 002: GVW 425 kN. Split in the proportions of the Australian general mass limits of a 6-axle
        semi-trailer (steer 6 t, dual-tyred tandem 16.5 t, tridem 20 t = 42.5 t), the vehicles of the DIVINE
        Camerons Creek tests: 60 + 2 x 82.5 + 3 x 66.667 kN = 425 kN.
      tractor_axles: >-
        Steer + tandem drive = 3 tractor axles, tridem trailer (seed 002, section 2).
      kingpin_position: >-
        Assumption: fifth wheel 0.25 m ahead of the drive-tandem centre (4.45 m), i.e. 0.90 m ahead of the
        last tractor axle (usual fifth-wheel lead of tandem-drive prime movers: 0-0.3 m ahead of the bogie
        centre). The bounce/pitch labelling of characteristic_frequencies is sensitive to it (SOURCES.md
        section 6).
      tractor_body_mass: >-
        Assumption: 7 t sprung 6x4 prime mover (tare ~9 t less ~2.1 t of axles); statics then give a kingpin
        load of 136 kN and the tractor body centre of mass 1.36 m behind the steer axle. The seed paper says
        only that the mass distribution was 'carefully chosen' for realistic frequencies.
      tractor_radius_of_gyration: >-
        Assumption: 1.4 m, about 0.25 x the ~6 m prime-mover body length.
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 13.3 m.
      axle_masses: >-
        Assumption tuned to the paper's hop bands: drive and trailer axles 800 kg (with the 3.5 MN/m tyres
        and the 0.724 MN/m air springs, the paper's air-suspension hop 11.57-11.74 Hz requires <= ~800 kg;
        steel hop then 13.05-13.35 Hz, paper 12.25-13.5 Hz); steer axle 480 kg (hop 12.7 Hz with the 1.25
        MN/m steer spring; lighter than a typical 500-700 kg steer axle, needed to stay <= 13.5 Hz).
      suspension_stiffness: >-
        DIVINE Table 2 (seed 002, after Fu & Cebon 2002) reconstructed, per spring -> per axle (2 springs):
        drive 'tandem 4-spring, 14 leaf 1.00 kN/m' = 1.00 MN/m -> 2.0 MN/m; tridem '0.94MN/m' -> 1.88 MN/m.
        DEVIATION: steer printed '0.25 kN/m' = 0.25 MN/m per spring (0.5 MN/m per axle) is raised to 1.25
        MN/m per axle - with 0.5 MN/m the lowest (front-end) bounce mode of this model is 1.60 Hz (air 1.43
        Hz), steer hop 10.9 Hz, and no choice of mass or inertia in realistic ranges brings the bounce mode
        to the paper's 2 Hz (SOURCES.md).
      suspension_damping: >-
        DIVINE Table 2 'steel leaf suspension damping (single) 6.60 MN-s/m', read as 6.60 kN s/m per spring
        (MN is a unit error: 6.6 MN s/m would lock the suspension) -> 13.2 kN s/m per axle, all axles. Kept
        as published although it gives only ~4 % of critical in the body modes (computed, SOURCES.md section
        4).
      tyre_stiffness: >-
        DIVINE Table 2 reconstructed, per axle: steer tyre printed '8.75 MN/m' read as 0.875 MN/m per tyre
        (decimal slip; 8.75 MN/m is ~9x a truck tyre) -> 1.75 MN/m for 2 singles; 'drive/rear axle tire
        stiffness (dual tire) 1.75 MN/m' per dual set -> 3.5 MN/m per axle. Consistent with the 875 kN/m
        front and ~3.5 MN/m rear wheel-station values of Wang & Huang (1992) that Table 2 echoes.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  DIVINE_air:
    description: "six-axle tractor semi-trailer of the DIVINE bridge tests, GVW 425 kN, air (drive + trailer axles; steel steer) suspension (seed 002 Table 2 after Fu & Cebon 2002)"
    class: trailer_truck
    axles: 6
    tare_weight: 156960.0   # [N] 16000 kg: empty (tare) gross weight
    legal_weight: 425000.0   # [N] 425 kN: legal (fully loaded) gross weight
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.8, 1.3, 7.1, 1.31, 1.31]   # [m] assumption (see sources)
      axle_loads:
        - 60000.0      # 60.000 kN = 6116.2 kg, steer 6.0 t share
        - 82500.0      # 82.500 kN = 8409.8 kg, drive tandem 16.5 t share
        - 82500.0      # 82.500 kN = 8409.8 kg, drive tandem 16.5 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
        - 66666.667    # 66.667 kN = 6795.8 kg, tridem 20 t share
      tractor_axles: 3
      kingpin_position: 4.2   # [m] behind the front axle
      tractor_body_mass: 7000.0   # [kg] sprung
      tractor_radius_of_gyration: 1.4   # [m]
      trailer_radius_of_gyration: 3.8   # [m]
      axle_masses: [480.0, 800.0, 800.0, 800.0, 800.0, 800.0]   # [kg] unsprung, per axle
      suspension_stiffness: [1250000.0, 724000.0, 724000.0, 724000.0, 724000.0, 724000.0]   # [N/m] per axle
      suspension_damping: [13200.0, 34000.0, 34000.0, 30000.0, 30000.0, 30000.0]   # [N s/m] per axle
      tyre_stiffness: [1750000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0, 3500000.0]   # [N/m] per axle
      tyre_damping: [4000.0, 8000.0, 8000.0, 8000.0, 8000.0, 8000.0]   # [N s/m] per axle
    sources:
      tare_weight: >-
        Assumption: 6x4 prime mover (~9 t) + tri-axle semi-trailer (~7 t).
      legal_weight: >-
        Seed 002: the test vehicle's GVW 425 kN, the Australian general mass limit of a six-axle semi-trailer (steer 6 t + tandem 16.5 t + tridem 20 t = 42.5 t).
      axle_spacings: >-
        Assumption (the seed paper takes the geometry from the DIVINE report but does not print it):
        Australian six-axle semi-trailer (prime mover 6x4 + tri-axle trailer) - steer to first drive axle
        3.80 m, tandem spread 1.30 m, drive to first trailer axle 7.10 m, tridem spread 1.31 m (overall axle
        spread 14.82 m).
      axle_loads: >-
        Seed 002: GVW 425 kN. Split in the proportions of the Australian general mass limits of a 6-axle
        semi-trailer (steer 6 t, dual-tyred tandem 16.5 t, tridem 20 t = 42.5 t), the vehicles of the DIVINE
        Camerons Creek tests: 60 + 2 x 82.5 + 3 x 66.667 kN = 425 kN.
      tractor_axles: >-
        Steer + tandem drive = 3 tractor axles, tridem trailer (seed 002, section 2).
      kingpin_position: >-
        Assumption: fifth wheel 0.25 m ahead of the drive-tandem centre (4.45 m), i.e. 0.90 m ahead of the
        last tractor axle (usual fifth-wheel lead of tandem-drive prime movers: 0-0.3 m ahead of the bogie
        centre). The bounce/pitch labelling of characteristic_frequencies is sensitive to it (SOURCES.md
        section 6).
      tractor_body_mass: >-
        Assumption: 7 t sprung 6x4 prime mover (tare ~9 t less ~2.1 t of axles); statics then give a kingpin
        load of 136 kN and the tractor body centre of mass 1.36 m behind the steer axle. The seed paper says
        only that the mass distribution was 'carefully chosen' for realistic frequencies.
      tractor_radius_of_gyration: >-
        Assumption: 1.4 m, about 0.25 x the ~6 m prime-mover body length.
      trailer_radius_of_gyration: >-
        Assumption: uniform slender body, L_s / sqrt(12) with L_s = (last axle - kingpin) + 1.2 m kingpin
        set-back + 1.5 m rear overhang, to 0.1 m. Here L_s = 13.3 m.
      axle_masses: >-
        Assumption tuned to the paper's hop bands: drive and trailer axles 800 kg (with the 3.5 MN/m tyres
        and the 0.724 MN/m air springs, the paper's air-suspension hop 11.57-11.74 Hz requires <= ~800 kg;
        steel hop then 13.05-13.35 Hz, paper 12.25-13.5 Hz); steer axle 480 kg (hop 12.7 Hz with the 1.25
        MN/m steer spring; lighter than a typical 500-700 kg steer axle, needed to stay <= 13.5 Hz).
      suspension_stiffness: >-
        DIVINE Table 2 reconstructed: 'drive axle and rear axle air suspension (Iso) 3.62 MN/m' read as
        0.362 MN/m per air spring (decimal slip like the steer tyre; 3.62 MN/m per spring would be stiffer
        than the steel springs and give a higher, not lower, bounce than steel) -> 0.724 MN/m per axle (2
        air springs) on drive and trailer axles. Steer axle stays steel leaf (Table 2 lists air only for
        drive and rear axles), same 1.25 MN/m as DIVINE_steel (deviation, see there).
      suspension_damping: >-
        DIVINE Table 2: air-suspension dampers 17 kN s/m (drive) and 15 kN s/m (rear) per damper, 2 dampers
        per axle -> 34 and 30 kN s/m; steer steel leaf 13.2 kN s/m as DIVINE_steel. Air suspensions rely on
        hydraulic dampers and run at ~15-25 % of critical (Cebon 1999 ch. 3); here 9-19 % in the body modes
        (computed, SOURCES.md section 6).
      tyre_stiffness: >-
        DIVINE Table 2 reconstructed, per axle: steer tyre printed '8.75 MN/m' read as 0.875 MN/m per tyre
        (decimal slip; 8.75 MN/m is ~9x a truck tyre) -> 1.75 MN/m for 2 singles; 'drive/rear axle tire
        stiffness (dual tire) 1.75 MN/m' per dual set -> 3.5 MN/m per axle. Consistent with the 875 kN/m
        front and ~3.5 MN/m rear wheel-station values of Wang & Huang (1992) that Table 2 echoes.
      tyre_damping: >-
        2.0 kN s/m per tyre (DIVINE Table 2 'tyre damping (single tyre) 2.00 kN-s/m'): 4 kN s/m for two
        single tyres, 8 kN s/m for two dual sets.

  car:
    description: "two-axle passenger car, light car model of Zhou & Chen (2014, seed 001) Tables 4-5"
    class: car
    axles: 2
    tare_weight: 12753.0   # [N] 1300 kg: empty (kerb mass + driver) gross weight
    legal_weight: 17658.0   # [N] 1800 kg: legal (maximum authorised) gross weight
    model: rigid_truck
    parameters:
      axle_spacings: [2.68]   # [m] 2 x 1.34 m (ZC14 Table 5)
      axle_loads:
        - 7901.955     # 805.5 kg = 1460 kg / 2 body + 2 x 37.75 kg wheels
        - 7901.955     # 805.5 kg
      axle_masses: [75.5, 75.5]   # [kg] unsprung, per axle (2 x 37.75 kg)
      suspension_stiffness: [217460.0, 217460.0]   # [N/m] per axle (2 x 108 730)
      suspension_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
      tyre_stiffness: [351000.0, 351000.0]   # [N/m] per axle (2 x 175 500)
      tyre_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
      pitch_inertia: 1500.0   # [kg m^2]
    sources:
      tare_weight: >-
        Assumption: kerb mass of a mid-size saloon 1.2-1.4 t plus a 75 kg driver, taken as 1.3 t.
      legal_weight: >-
        Assumption: maximum authorised mass of a mid-size saloon (typically 1.7-1.9 t), 1.8 t; TVDUM Fig. 3
        V1 (sedan) weighs 1760 kg.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, light car: axles 1.34 m ahead of and behind the body's centre of mass
        (D1 = D2 = 1.34 m), so a 2.68 m wheelbase.
      axle_loads: >-
        Statics of Zhou & Chen (2014) Table 4, light car: body 1460 kg centred between the axles (D1 = D2)
        and 2 x 37.75 kg wheels per axle -> 805.5 kg x 9.81 m/s^2 per axle (GVW 1611 kg = 15.80 kN).
      axle_masses: >-
        Zhou & Chen (2014) Table 4, light car: axle block 37.75 kg per wheel, 2 wheels per axle.
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: upper vertical spring 108 730 N/m per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, light car: upper vertical damping 727.5 N s/m per wheel, 2 per axle.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: lower vertical spring 175 500 N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, light car: lower vertical damping 727.5 N s/m per wheel, 2 per axle.
      pitch_inertia: >-
        Zhou & Chen (2014) Table 4, light car: pitching moment of inertia of the body 1500 kg m^2.

  van:
    description: "two-axle van / light truck (TVDUM Table 1 V2-V3 class), light truck model of Zhou & Chen (2014, seed 001) Tables 4-5"
    class: van
    axles: 2
    tare_weight: 24525.0   # [N] 2500 kg: empty (kerb mass + driver) gross weight
    legal_weight: 47774.7   # [N] 4870 kg: legal (fully loaded) gross weight
    model: rigid_truck
    parameters:
      axle_spacings: [3.64]   # [m] 2 x 1.82 m (ZC14 Table 5)
      axle_loads:
        - 23887.35     # 2435 kg = 4450 kg / 2 body + 2 x 105 kg wheels
        - 23887.35     # 2435 kg
      axle_masses: [210.0, 210.0]   # [kg] unsprung, per axle (2 x 105 kg)
      suspension_stiffness: [250000.0, 250000.0]   # [N/m] per axle (2 x 125 000)
      suspension_damping: [5000.0, 5000.0]   # [N s/m] per axle (2 x 2500)
      tyre_stiffness: [975000.0, 975000.0]   # [N/m] per axle (2 x 487 500)
      tyre_damping: [2000.0, 2000.0]   # [N s/m] per axle (2 x 1000)
      pitch_inertia: 13274.0   # [kg m^2]
    sources:
      tare_weight: >-
        Assumption: kerb mass of a 3.5-5 t panel van or light truck (typically 2.0-2.8 t) plus driver, 2.5 t.
      legal_weight: >-
        Assumption: the Zhou & Chen (2014) light truck as modelled (4870 kg) is taken as fully loaded; TVDUM
        Fig. 3 V3 (microbus, 3.6 m) weighs 4570 kg.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, light truck: D1 = D2 = 1.82 m, so a 3.64 m wheelbase (TVDUM Fig. 3 V3:
        3.60 m).
      axle_loads: >-
        Statics of Zhou & Chen (2014) Table 4, light truck: body 4450 kg centred between the axles and
        2 x 105 kg wheels per axle -> 2435 kg x 9.81 m/s^2 per axle (GVW 4870 kg = 47.77 kN).
      axle_masses: >-
        Zhou & Chen (2014) Table 4, light truck: axle block 105 kg per wheel, 2 wheels per axle.
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: upper vertical spring 125 000 N/m per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, light truck: upper vertical damping 2500 N s/m per wheel, 2 per axle.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: lower vertical spring 487 500 N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, light truck: lower vertical damping 1000 N s/m per wheel, 2 per axle.
      pitch_inertia: >-
        Zhou & Chen (2014) Table 4, light truck: pitching moment of inertia of the body 13 274 kg m^2.

  car_3d:
    description: "spatial (bounce, pitch, roll; left and right wheels) two-axle passenger car, light car model of Zhou & Chen (2014, seed 001) Tables 4-5"
    class: car
    axles: 2
    tare_weight: 12753.0   # [N] 1300 kg: empty (kerb mass + driver) gross weight
    legal_weight: 17658.0   # [N] 1800 kg: legal (maximum authorised) gross weight
    model: rigid_truck_3d
    parameters:
      axle_spacings: [2.68]   # [m] 2 x 1.34 m (ZC14 Table 5)
      axle_loads:
        - 7901.955     # 805.5 kg = 1460 kg / 2 body + 2 x 37.75 kg wheels
        - 7901.955     # 805.5 kg
      axle_masses: [75.5, 75.5]   # [kg] unsprung, per axle (2 x 37.75 kg)
      suspension_stiffness: [217460.0, 217460.0]   # [N/m] per axle (2 x 108 730)
      suspension_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
      tyre_stiffness: [351000.0, 351000.0]   # [N/m] per axle (2 x 175 500)
      tyre_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
      pitch_inertia: 1500.0   # [kg m^2]
      roll_inertia: 450.0   # [kg m^2]
      track_width: 1.6   # [m] 2 x 0.8 m (ZC14 Table 5)
      lateral_suspension_stiffness: [163100.0, 163100.0]   # [N/m] per axle (2 x 81 550)
      lateral_suspension_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
      lateral_tyre_stiffness: [117000.0, 117000.0]   # [N/m] per axle (2 x 58 500)
      lateral_tyre_damping: [1455.0, 1455.0]   # [N s/m] per axle (2 x 727.5)
    sources:
      tare_weight: >-
        Assumption: kerb mass of a mid-size saloon 1.2-1.4 t plus a 75 kg driver, taken as 1.3 t.
      legal_weight: >-
        Assumption: maximum authorised mass of a mid-size saloon (typically 1.7-1.9 t), 1.8 t; TVDUM Fig. 3
        V1 (sedan) weighs 1760 kg.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, light car: axles 1.34 m ahead of and behind the body's centre of mass
        (D1 = D2 = 1.34 m), so a 2.68 m wheelbase.
      axle_loads: >-
        Statics of Zhou & Chen (2014) Table 4, light car: body 1460 kg centred between the axles (D1 = D2)
        and 2 x 37.75 kg wheels per axle -> 805.5 kg x 9.81 m/s^2 per axle (GVW 1611 kg = 15.80 kN).
      axle_masses: >-
        Zhou & Chen (2014) Table 4, light car: axle block 37.75 kg per wheel, 2 wheels per axle.
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: upper vertical spring 108 730 N/m per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, light car: upper vertical damping 727.5 N s/m per wheel, 2 per axle.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: lower vertical spring 175 500 N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, light car: lower vertical damping 727.5 N s/m per wheel, 2 per axle.
      pitch_inertia: >-
        Zhou & Chen (2014) Table 4, light car: pitching moment of inertia of the body 1500 kg m^2.
      roll_inertia: >-
        Zhou & Chen (2014) Table 4, light car: rolling moment of inertia of the body 450.0 kg m^2.
      lateral_suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: upper lateral spring 81 550 N/m per wheel, 2 per axle.
      lateral_suspension_damping: >-
        Zhou & Chen (2014) Table 4, light car: upper vertical/lateral damping 727.5 N s/m per wheel (one
        value for both directions), 2 per axle.
      lateral_tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light car: lower lateral spring 58 500 N/m per wheel, 2 per axle. With
        the body's lateral DOF and each wheel's, the car has ZC's 12 DOFs (7 vertical, 5 lateral); ZC give
        no heights, so the lateral springs act at the roll axis (lateral_spring_height 0).
      lateral_tyre_damping: >-
        Zhou & Chen (2014) Table 4, light car: lower vertical/lateral damping 727.5 N s/m per wheel, 2 per
        axle.
      track_width: >-
        Zhou & Chen (2014) Table 5, light car: W1 = 0.8 m from the body's centre line to
        each wheel (W2 not printed, taken equal: a symmetric vehicle), so a 1.6 m track. Axle roll inertia:
        the builder's default m_a (b/2)^2, which is exact for ZC's separate left and right axle blocks of
        equal mass (two point masses at +-b/2: hop and roll are their mean and half-difference).

  van_3d:
    description: "spatial (bounce, pitch, roll; left and right wheels) two-axle van / light truck (TVDUM Table 1 V2-V3 class), light truck model of Zhou & Chen (2014, seed 001) Tables 4-5"
    class: van
    axles: 2
    tare_weight: 24525.0   # [N] 2500 kg: empty (kerb mass + driver) gross weight
    legal_weight: 47774.7   # [N] 4870 kg: legal (fully loaded) gross weight
    model: rigid_truck_3d
    parameters:
      axle_spacings: [3.64]   # [m] 2 x 1.82 m (ZC14 Table 5)
      axle_loads:
        - 23887.35     # 2435 kg = 4450 kg / 2 body + 2 x 105 kg wheels
        - 23887.35     # 2435 kg
      axle_masses: [210.0, 210.0]   # [kg] unsprung, per axle (2 x 105 kg)
      suspension_stiffness: [250000.0, 250000.0]   # [N/m] per axle (2 x 125 000)
      suspension_damping: [5000.0, 5000.0]   # [N s/m] per axle (2 x 2500)
      tyre_stiffness: [975000.0, 975000.0]   # [N/m] per axle (2 x 487 500)
      tyre_damping: [2000.0, 2000.0]   # [N s/m] per axle (2 x 1000)
      pitch_inertia: 13274.0   # [kg m^2]
      roll_inertia: 2403.0   # [kg m^2]
      track_width: 1.8   # [m] 2 x 0.9 m (ZC14 Table 5)
      lateral_suspension_stiffness: [187500.0, 187500.0]   # [N/m] per axle (2 x 93 750)
      lateral_suspension_damping: [5000.0, 5000.0]   # [N s/m] per axle (2 x 2500)
      lateral_tyre_stiffness: [325000.0, 325000.0]   # [N/m] per axle (2 x 162 500)
      lateral_tyre_damping: [2000.0, 2000.0]   # [N s/m] per axle (2 x 1000)
    sources:
      tare_weight: >-
        Assumption: kerb mass of a 3.5-5 t panel van or light truck (typically 2.0-2.8 t) plus driver, 2.5 t.
      legal_weight: >-
        Assumption: the Zhou & Chen (2014) light truck as modelled (4870 kg) is taken as fully loaded; TVDUM
        Fig. 3 V3 (microbus, 3.6 m) weighs 4570 kg.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, light truck: D1 = D2 = 1.82 m, so a 3.64 m wheelbase (TVDUM Fig. 3 V3:
        3.60 m).
      axle_loads: >-
        Statics of Zhou & Chen (2014) Table 4, light truck: body 4450 kg centred between the axles and
        2 x 105 kg wheels per axle -> 2435 kg x 9.81 m/s^2 per axle (GVW 4870 kg = 47.77 kN).
      axle_masses: >-
        Zhou & Chen (2014) Table 4, light truck: axle block 105 kg per wheel, 2 wheels per axle.
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: upper vertical spring 125 000 N/m per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, light truck: upper vertical damping 2500 N s/m per wheel, 2 per axle.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: lower vertical spring 487 500 N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, light truck: lower vertical damping 1000 N s/m per wheel, 2 per axle.
      pitch_inertia: >-
        Zhou & Chen (2014) Table 4, light truck: pitching moment of inertia of the body 13 274 kg m^2.
      roll_inertia: >-
        Zhou & Chen (2014) Table 4, light truck: rolling moment of inertia of the body 2403.0 kg m^2.
      lateral_suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: upper lateral spring 93 750 N/m per wheel, 2 per axle.
      lateral_suspension_damping: >-
        Zhou & Chen (2014) Table 4, light truck: upper vertical/lateral damping 2500 N s/m per wheel (one
        value for both directions), 2 per axle.
      lateral_tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, light truck: lower lateral spring 162 500 N/m per wheel, 2 per axle.
        With the body's lateral DOF and each wheel's, ZC's 12 DOFs (7 vertical, 5 lateral); ZC give no
        heights, so the lateral springs act at the roll axis (lateral_spring_height 0).
      lateral_tyre_damping: >-
        Zhou & Chen (2014) Table 4, light truck: lower vertical/lateral damping 1000 N s/m per wheel, 2 per
        axle.
      track_width: >-
        Zhou & Chen (2014) Table 5, light truck: W1 = 0.9 m from the body's centre line to
        each wheel (W2 not printed, taken equal: a symmetric vehicle), so a 1.8 m track. Axle roll inertia:
        the builder's default m_a (b/2)^2, which is exact for ZC's separate left and right axle blocks of
        equal mass (two point masses at +-b/2: hop and roll are their mean and half-difference).

  heavy_truck:
    description: "three-axle tractor-semitrailer, heavy truck model of Zhou & Chen (2014, seed 001) Tables 4-5 (vertical DOFs)"
    class: trailer_truck
    axles: 3
    tare_weight: 117720.0   # [N] 12000 kg
    legal_weight: 245936.7   # [N] 25070 kg, as modelled
    model: tractor_semitrailer
    parameters:
      axle_spacings: [3.66, 6.2]   # [m] D1 + D2 = 3.66, D3 + D4 = 6.2 (ZC14 Table 5)
      axle_loads:
        - 23593.0500     # 2405 kg (statics of ZC14 Tables 4-5)
        - 113294.4147     # 11548.87 kg
        - 109049.2353     # 11116.13 kg
      tractor_axles: 2
      kingpin_position: 3.66   # [m] behind the front axle: over axle 2 (D5 = D2, D6 = D3)
      tractor_body_mass: 3930.0   # [kg]
      tractor_pitch_inertia: 6273.0   # [kg m^2]
      trailer_pitch_inertia: 75360.0   # [kg m^2]
      axle_masses: [440.0, 3000.0, 2000.0]   # [kg] per axle (2 x 220, 2 x 1500, 2 x 1000)
      suspension_stiffness: [560000.0, 4940000.0, 8460000.0]   # [N/m] per axle (2 x upper vertical)
      suspension_damping: [10000.0, 60000.0, 80000.0]   # [N s/m] per axle (2 x upper)
      tyre_stiffness: [3460000.0, 7480000.0, 9200000.0]   # [N/m] per axle (2 x lower vertical)
      tyre_damping: [2400.0, 7800.0, 8600.0]   # [N s/m] per axle (2 x lower)
    sources:
      tare_weight: >-
        Assumption: kerb mass of a two-axle tractor with a single-axle semitrailer, about 12 t (as M4).
      legal_weight: >-
        Assumption: the Zhou & Chen (2014) heavy truck as modelled (25.07 t) is taken as fully loaded; the
        GB 1589-2016 limit of a three-axle combination is 27 t.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, heavy truck: D1 = D2 = 1.83 m (axles 1 and 2 from the tractor's centre of
        mass), D3 = 3.60 m and D4 = 2.60 m (axles 2 and 3 from the trailer's), so 3.66 m and 6.20 m.
      axle_loads: >-
        Statics of Zhou & Chen (2014) Tables 4-5: tractor body 3930 kg midway between axles 1 and 2;
        trailer body 15700 kg 3.60 m behind the pin (over axle 2) and 2.60 m ahead of axle 3, so the pin
        carries 15700 x 2.6/6.2 = 6583.87 kg; plus the axle blocks (2 x 220, 2 x 1500, 2 x 1000 kg):
        2405, 11548.87 and 11116.13 kg x 9.81 m/s^2 (GVW 25070 kg = 245.94 kN).
      tractor_axles: >-
        Zhou & Chen (2014): axles 1 and 2 under the tractor (rigid body 1), axle 3 under the trailer (2).
      kingpin_position: >-
        Zhou & Chen (2014) Table 5: D5 = D2 = 1.83 m and D6 = D3 = 3.60 m put the pin over axle 2.
      tractor_body_mass: >-
        Zhou & Chen (2014) Table 4, heavy truck: rigid body 1, 3930 kg.
      tractor_pitch_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: pitching moment of inertia of rigid body 1, 6273 kg m^2.
      trailer_pitch_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: pitching moment of inertia of rigid body 2, 75360 kg m^2.
      axle_masses: >-
        Zhou & Chen (2014) Table 4, heavy truck: axle blocks 220, 1500 and 1000 kg per wheel, 2 per axle (the
        table gives one value for the left and the right block).
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper vertical springs 280 000, 2 470 000 and 4 230 000 N/m
        per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper damping 5000, 30 000 and 40 000 N s/m per wheel.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower vertical springs 1 730 000, 3 740 000 and 4 600 000
        N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower damping 1200, 3900 and 4300 N s/m per wheel.

  heavy_truck_3d:
    description: "spatial (bounce, pitch, roll; left and right wheels) three-axle tractor-semitrailer, heavy truck model of Zhou & Chen (2014, seed 001) Tables 4-5"
    class: trailer_truck
    axles: 3
    tare_weight: 117720.0   # [N] 12000 kg
    legal_weight: 245936.7   # [N] 25070 kg, as modelled
    model: tractor_semitrailer_3d
    parameters:
      axle_spacings: [3.66, 6.2]   # [m] D1 + D2 = 3.66, D3 + D4 = 6.2 (ZC14 Table 5)
      axle_loads:
        - 23593.0500     # 2405 kg (statics of ZC14 Tables 4-5)
        - 113294.4147     # 11548.87 kg
        - 109049.2353     # 11116.13 kg
      tractor_axles: 2
      kingpin_position: 3.66   # [m] behind the front axle: over axle 2 (D5 = D2, D6 = D3)
      tractor_body_mass: 3930.0   # [kg]
      tractor_pitch_inertia: 6273.0   # [kg m^2]
      trailer_pitch_inertia: 75360.0   # [kg m^2]
      axle_masses: [440.0, 3000.0, 2000.0]   # [kg] per axle (2 x 220, 2 x 1500, 2 x 1000)
      suspension_stiffness: [560000.0, 4940000.0, 8460000.0]   # [N/m] per axle (2 x upper vertical)
      suspension_damping: [10000.0, 60000.0, 80000.0]   # [N s/m] per axle (2 x upper)
      tyre_stiffness: [3460000.0, 7480000.0, 9200000.0]   # [N/m] per axle (2 x lower vertical)
      tyre_damping: [2400.0, 7800.0, 8600.0]   # [N s/m] per axle (2 x lower)
      tractor_roll_inertia: 6300.0   # [kg m^2]
      trailer_roll_inertia: 25447.0   # [kg m^2]
      track_width: 2.2   # [m] 2 x 1.10 m (ZC14 Table 5)
      lateral_suspension_stiffness: [420000.0, 3705000.0, 6345000.0]   # [N/m] per axle (2 x upper lateral)
      lateral_suspension_damping: [10000.0, 60000.0, 80000.0]   # [N s/m] per axle (2 x upper)
      lateral_tyre_stiffness: [1154000.0, 2494000.0, 3066000.0]   # [N/m] per axle (2 x lower lateral)
      lateral_tyre_damping: [2400.0, 7800.0, 8600.0]   # [N s/m] per axle (2 x lower)
    sources:
      tare_weight: >-
        Assumption: kerb mass of a two-axle tractor with a single-axle semitrailer, about 12 t (as M4).
      legal_weight: >-
        Assumption: the Zhou & Chen (2014) heavy truck as modelled (25.07 t) is taken as fully loaded; the
        GB 1589-2016 limit of a three-axle combination is 27 t.
      axle_spacings: >-
        Zhou & Chen (2014) Table 5, heavy truck: D1 = D2 = 1.83 m (axles 1 and 2 from the tractor's centre of
        mass), D3 = 3.60 m and D4 = 2.60 m (axles 2 and 3 from the trailer's), so 3.66 m and 6.20 m.
      axle_loads: >-
        Statics of Zhou & Chen (2014) Tables 4-5: tractor body 3930 kg midway between axles 1 and 2;
        trailer body 15700 kg 3.60 m behind the pin (over axle 2) and 2.60 m ahead of axle 3, so the pin
        carries 15700 x 2.6/6.2 = 6583.87 kg; plus the axle blocks (2 x 220, 2 x 1500, 2 x 1000 kg):
        2405, 11548.87 and 11116.13 kg x 9.81 m/s^2 (GVW 25070 kg = 245.94 kN).
      tractor_axles: >-
        Zhou & Chen (2014): axles 1 and 2 under the tractor (rigid body 1), axle 3 under the trailer (2).
      kingpin_position: >-
        Zhou & Chen (2014) Table 5: D5 = D2 = 1.83 m and D6 = D3 = 3.60 m put the pin over axle 2.
      tractor_body_mass: >-
        Zhou & Chen (2014) Table 4, heavy truck: rigid body 1, 3930 kg.
      tractor_pitch_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: pitching moment of inertia of rigid body 1, 6273 kg m^2.
      trailer_pitch_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: pitching moment of inertia of rigid body 2, 75360 kg m^2.
      axle_masses: >-
        Zhou & Chen (2014) Table 4, heavy truck: axle blocks 220, 1500 and 1000 kg per wheel, 2 per axle (the
        table gives one value for the left and the right block).
      suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper vertical springs 280 000, 2 470 000 and 4 230 000 N/m
        per wheel, 2 per axle.
      suspension_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper damping 5000, 30 000 and 40 000 N s/m per wheel.
      tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower vertical springs 1 730 000, 3 740 000 and 4 600 000
        N/m per wheel, 2 per axle.
      tyre_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower damping 1200, 3900 and 4300 N s/m per wheel.
      tractor_roll_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: rolling moment of inertia of rigid body 1, 6300 kg m^2.
      trailer_roll_inertia: >-
        Zhou & Chen (2014) Table 4, heavy truck: rolling moment of inertia of rigid body 2, 25447 kg m^2.
      lateral_suspension_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper lateral springs 210 000, 1 852 500 and 3 172 500 N/m
        per wheel on axles 1-3, 2 per axle.
      lateral_suspension_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: upper vertical/lateral damping 5000, 30 000 and 40 000
        N s/m per wheel (one value for both directions), 2 per axle.
      lateral_tyre_stiffness: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower lateral springs 577 000, 1 247 000 and 1 533 000 N/m
        per wheel, 2 per axle. With both bodies' lateral DOFs and each wheel's, ZC's 19 DOFs (11 vertical,
        8 lateral: the fifth wheel couples the bodies vertically only); ZC give no heights, so the lateral
        springs act at the roll axes (lateral_spring_height 0).
      lateral_tyre_damping: >-
        Zhou & Chen (2014) Table 4, heavy truck: lower vertical/lateral damping 1200, 3900 and 4300 N s/m
        per wheel (one value for both directions), 2 per axle.
      track_width: >-
        Zhou & Chen (2014) Table 5, heavy truck: W1 = W2 = 1.10 m from the centre line to the left and the
        right axle blocks, so a 2.2 m track on every axle (the table gives no width for body 2's axle; taken
        equal). Axle roll inertia: the builder's default m_a (b/2)^2, exact for ZC's separate left and right
        axle blocks. The fifth wheel is free in roll, as ZC's one pin constraint.
