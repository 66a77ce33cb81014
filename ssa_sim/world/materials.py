"""Built-in materials (a world file may add or override them under `materials:`)."""

from __future__ import annotations

from ssa_sim.world.schema import MaterialSpec

BUILTIN_MATERIALS: dict[str, MaterialSpec] = {
    "concrete": MaterialSpec(colour=(176, 172, 162), roof_colour=(110, 108, 104), facade="office"),
    "concrete_dark": MaterialSpec(colour=(132, 128, 122), roof_colour=(92, 90, 88), facade="office"),
    "office_grey": MaterialSpec(
        colour=(168, 170, 172), roof_colour=(96, 96, 98), facade="office", storey_m=3.6
    ),
    "brick": MaterialSpec(
        colour=(150, 88, 66), roof_colour=(104, 98, 94), facade="residential", storey_m=3.0
    ),
    "brick_dark": MaterialSpec(
        colour=(112, 66, 52), roof_colour=(70, 62, 58), facade="residential", storey_m=3.0
    ),
    "residential_light": MaterialSpec(
        colour=(196, 186, 168), roof_colour=(116, 100, 92), facade="residential", storey_m=2.9
    ),
    "industrial": MaterialSpec(
        colour=(150, 156, 160), roof_colour=(118, 120, 122), facade="industrial", storey_m=6.0, bay_m=6.0
    ),
    # The aerospace faculty of TU Delft: the blue building of the paper's Figure 8.
    "aerospace_blue": MaterialSpec(
        colour=(62, 104, 176), roof_colour=(88, 92, 100), facade="office", storey_m=3.8, jitter=0.02
    ),
    # Concrete high-rise with ribbon windows (faculty of architecture, 14 storeys).
    "architecture": MaterialSpec(
        colour=(186, 180, 166),
        roof_colour=(100, 98, 96),
        facade="office",
        storey_m=3.55,
        bay_m=3.0,
        jitter=0.02,
    ),
    "glass": MaterialSpec(colour=(120, 146, 160), roof_colour=(90, 94, 98), facade="office", bay_m=1.8),
    "chimney": MaterialSpec(colour=(150, 130, 116), roof_colour=(60, 56, 54), facade="plain", jitter=0.03),
    "chimney_concrete": MaterialSpec(
        colour=(172, 168, 160), roof_colour=(60, 56, 54), facade="plain", jitter=0.03
    ),
    "metal": MaterialSpec(colour=(160, 164, 168), roof_colour=(140, 142, 146), facade="plain"),
}
