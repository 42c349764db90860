import math

import pytest
import torch

from tress.models import CONFIGS, HairModel, ModelConfig, count_parameters, get_config
from tress.models.curl_vae import CURL_CODE, CurlVAE, clump_phases
from tress.models.densify import Densifier, GuideBlend, nearest_guide_copy, nearest_guides
from tress.models.guide_vae import GuideVAE
from tress.models.helix import OVERTONES, Helix, canonical, cos_sin_turns, unit
from tress.models.layers import DepthToSpace, cell_index, sample_grid, scatter_mean
from tress.models.losses import density_loss, kl_divergence, root_histogram
from tress.models.strand import StrandDecoder, StrandEncoder
from tress.runtime.torch_generate import density_roots_torch, generate
from tress.tools.parametric_hair import sample_batch

SMALL = CONFIGS["small"]
G, D = 64, 64


def make_batch(b: int = 2, g: int = G, d: int = D, seed: int = 0) -> dict[str, torch.Tensor]:
    return sample_batch(b, g, d, seed)


@pytest.fixture(scope="module", autouse=True)
def one_thread():
    """These tensors are small: one thread is as fast, and two threads on a shared 2-core
    machine slow down many times over when another process holds a core."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="module")
def batch():
    return make_batch()


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    return HairModel("small").eval()


def test_batch_is_float32_in_loader_shapes(batch):
    assert batch["guide_low"].shape == (2, G, 16, 3) and batch["dense_high"].shape == (2, D, 32, 3)
    assert all(v.dtype == torch.float32 for v in batch.values())
    assert batch["guide_uv"].min() >= 0 and batch["guide_uv"].max() <= 1


# -- shapes of every module


@pytest.mark.parametrize("length", [16, 32])
def test_strand_codec_shapes(length):
    torch.manual_seed(0)
    encoder, decoder = StrandEncoder(length, 16, 32), StrandDecoder(length, 16, 32, 48)
    assert encoder(torch.randn(2, 5, length, 3)).shape == (2, 5, 32)
    assert decoder(torch.randn(2, 5, 48)).shape == (2, 5, length, 3)


def test_depth_to_space_1d_uses_pixel_shuffle_order():
    x = torch.arange(2 * 6 * 3, dtype=torch.float32).view(2, 6, 3)  # (N, C r, L), r = 2
    y = DepthToSpace(2)(x)
    assert y.shape == (2, 3, 6)
    assert torch.equal(y[:, 1, 2 * 1 + 1], x[:, 1 * 2 + 1, 1])  # channel c r + i -> l r + i


def test_guide_vae_shapes(batch, model):
    cfg = SMALL
    vae: GuideVAE = model.guides
    guide_roots = model.roots(batch["guide_uv"], batch["guide_root"])
    mu, logvar = vae.encode(guide_roots, batch["guide_low"], batch["dense_uv"], batch["dense_low"])
    assert mu.shape == logvar.shape == (2, cfg.latent)
    field, density = vae.decode(mu)
    assert field.grid.shape == (2, cfg.conv_widths[0], cfg.grid, cfg.grid)
    assert field.context.shape == (2, cfg.point_widths[-1])
    assert density.shape == (2, 2, cfg.grid, cfg.grid)
    features = vae.local_features(field, guide_roots)
    assert features.shape == (2, G, cfg.local_features)
    curves = vae.curves(features)
    assert curves.shape == (2, G, 16, 3)
    assert torch.all(curves[:, :, 0] == 0)  # root-centred exactly


def test_densifier_and_curl_vae_shapes(batch, model):
    cfg = SMALL
    points = torch.randn(2, G, cfg.point_widths[0])
    dense = Densifier(cfg.point_widths[0], cfg.message_width, cfg.neighbours, cfg.distance_eps)
    near = nearest_guides(batch["dense_uv"], batch["guide_uv"], cfg.neighbours)
    assert dense(batch["dense_uv"], batch["guide_uv"], points, *near).shape == (2, D, cfg.point_widths[0])
    near = nearest_guides(batch["dense_uv"], batch["guide_uv"][:, :3], cfg.neighbours)  # fewer than 8
    few = dense(batch["dense_uv"], batch["guide_uv"][:, :3], points[:, :3], *near)
    assert few.shape == (2, D, cfg.point_widths[0]) and torch.isfinite(few).all()

    curls: CurlVAE = model.curls
    local, z = torch.randn(2, D, cfg.local_features), torch.randn(2, cfg.latent)
    g = curls.hairstyle_curl(batch["dense_low"], batch["dense_root"], batch["dense_high"])
    assert g.shape == (2, cfg.curl_latent_size) and torch.isfinite(g).all()
    assert curls.curl_of(curls.standardise(g, z), z).sub(g).abs().max() < 1e-4
    near = nearest_guides(batch["dense_uv"], batch["guide_uv"], 1)[1][..., 0]
    phase = clump_phases(near, torch.randn(2, G, CURL_CODE))
    high = curls.curves(g, batch["dense_low"], batch["dense_root"], local, phase)
    assert high.shape == (2, D, 32, 3) and torch.isfinite(high).all()


# -- curls


def test_cos_sin_by_arithmetic_match_torch():
    u = torch.linspace(-3.0, 3.0, 10_001)
    cos, sin = cos_sin_turns(u)
    torch.testing.assert_close(cos, torch.cos(2 * math.pi * u.double()).float(), atol=2e-6, rtol=0)
    torch.testing.assert_close(sin, torch.sin(2 * math.pi * u.double()).float(), atol=2e-6, rtol=0)


def test_a_curl_shape_and_phase_round_trip():
    p = torch.randn(50, 4)
    shape, phase = canonical(p)
    torch.testing.assert_close(Helix.weights(shape, phase), p, atol=1e-5, rtol=0)
    assert (shape[:, 0] >= 0).all()
    torch.testing.assert_close(phase.norm(dim=-1), torch.ones(50))
    # A phase shift turns the phase and leaves the shape: the shape is what a network predicts.
    turned = Helix.weights(shape, torch.stack([phase[:, 0] * 0.6 - phase[:, 1] * 0.8,
                                               phase[:, 0] * 0.8 + phase[:, 1] * 0.6], -1))
    torch.testing.assert_close(canonical(turned)[0], shape, atol=1e-5, rtol=0)


def test_the_curl_fit_finds_a_hairstyles_pitch_radius_and_each_strands_phase(batch, model):
    """Helices of known pitch and radius at random phases on real low curves: the posterior fit
    gets the pitch and radius back, and each strand's phase."""
    curls: CurlVAE = model.curls
    low, root = batch["dense_low"], batch["dense_root"]
    gen = torch.Generator().manual_seed(4)
    phase = unit(torch.randn(2, D, 2, generator=gen))
    pitch, radius = torch.tensor([[25.0], [90.0]]), torch.tensor([0.008, 0.003])
    start = torch.tensor([[0.045], [0.008]])  # metres: a wave's long ramp, a coil's short one
    length = curls.helix.length(low)
    turns, ramp = pitch * length, curls.helix.ramp(length, start.expand_as(length))
    shape = torch.zeros(2, D, 3)
    shape[..., 0] = radius[:, None]
    none = torch.zeros(2, D, OVERTONES)
    high = curls.helix(low, root, turns, ramp, shape, none, phase)
    g = curls.hairstyle_curl(low, root, high)
    torch.testing.assert_close(g[:, [0, 1, 3]].exp(), torch.stack([pitch[:, 0], radius * 1e3, start[:, 0] * 1e3], -1),
                               rtol=0.03, atol=0)
    assert (g[:, 2] < 0.05).all()  # round helices: no counter-winding part
    wave = shape.clone()
    wave[..., 1] = shape[..., 0]  # counter-winding as much as winding: a planar wave
    flat = curls.hairstyle_curl(low, root, curls.helix(low, root, turns, ramp, wave, none, phase))
    torch.testing.assert_close(flat[:, 2], torch.ones(2), atol=0.05, rtol=0)
    found = curls.helix.phase_fit(low, root, high, turns, ramp, shape)
    assert ((unit(found) * phase).sum(-1) > 0.999).all()  # the phase, and amplitude 1: the shape's own
    torch.testing.assert_close(found.norm(dim=-1), torch.ones(2, D), atol=0.01, rtol=0)
    factor, fitted, overtones = curls.targets(g, low, root, high)
    torch.testing.assert_close(factor, torch.ones_like(factor), rtol=0.011, atol=0)
    # The turns grid's last step is 1.25 %: a long strand's phase can drift by a tenth of a turn
    # at the tip, so a few radii come back less exactly than the rest.
    error = (fitted[..., 0] - shape[..., 0]).abs() / shape[..., 0]
    assert (error < 0.05).float().mean() > 0.9 and (error < 0.15).all()


def test_overtones_turn_with_the_phase_and_come_back_from_the_fit(batch, model):
    """A curl's overtones are numbers of its own phase frame: turned into the world by a phase
    and back by its inverse they stay; the one-product forward equals the fits' bases weighted;
    and the targets find the overtones of known helices at random phases."""
    curls: CurlVAE = model.curls
    low, root = batch["dense_low"], batch["dense_root"]
    gen = torch.Generator().manual_seed(5)
    phase = unit(torch.randn(2, D, 2, generator=gen))
    overtones = torch.randn(2, D, OVERTONES, generator=gen) * 1e-3
    world = Helix.overtone_weights(overtones, phase)
    torch.testing.assert_close(Helix.overtone_weights(world, phase * torch.tensor([1.0, -1.0])), overtones,
                               atol=1e-8, rtol=0)
    # Waves of 4-8 turns a strand, where the band holds harmonics 2 and 3; ramps on the fit's grid
    pitch, start = torch.tensor([[16.0], [25.0]]), torch.tensor([[0.032], [0.008]])
    length = curls.helix.length(low)
    turns, ramp = pitch * length, curls.helix.ramp(length, start.expand_as(length))
    shape = torch.zeros(2, D, 3)
    shape[..., 0], shape[..., 1] = 0.008, 0.008  # a planar wave
    high = curls.helix(low, root, turns, ramp, shape, overtones, phase)
    frame = curls.helix.frame(low, root)
    weighted = (Helix.combine(curls.helix.basis(low, root, turns, ramp), Helix.weights(shape, phase))
                + Helix.combine(curls.helix.overtone_basis(frame, turns, ramp), world))
    torch.testing.assert_close(high, weighted, atol=1e-6, rtol=0)
    g = curls.hairstyle_curl(low, root, high)
    factor, fitted, found = curls.targets(g, low, root, high)
    fitted_turns, fitted_ramp = curls.turns_and_ramp(g, low, factor)
    fitted_phase = unit(curls.helix.phase_fit(low, root, high, fitted_turns, fitted_ramp, fitted))
    error = lambda o: (curls.helix(low, root, fitted_turns, fitted_ramp, fitted, o, fitted_phase)  # noqa: E731
                       - high).abs().mean((-1, -2))
    # The overtones found take most of what the helix alone leaves
    assert (error(found) < 0.5 * error(torch.zeros_like(found))).float().mean() > 0.9


def test_strands_take_the_curl_phase_of_their_nearest_guide():
    guide_uv = torch.tensor([[[0.2, 0.2], [0.8, 0.8]]])
    codes = torch.tensor([[[3.0, 0.0], [0.0, -0.5]]])
    dense_uv = torch.tensor([[[0.25, 0.1], [0.7, 0.9], [0.1, 0.3]]])
    phase = clump_phases(nearest_guides(dense_uv, guide_uv, 1)[1][..., 0], codes)
    torch.testing.assert_close(phase, torch.tensor([[[1.0, 0.0], [0.0, -1.0], [1.0, 0.0]]]))


def test_neighbour_attention_starts_as_the_inverse_distance_weights(batch):
    cfg = SMALL
    torch.manual_seed(0)
    paper = Densifier(cfg.point_widths[0], cfg.message_width, cfg.neighbours, cfg.distance_eps)
    learned = Densifier(cfg.point_widths[0], cfg.message_width, cfg.neighbours, cfg.distance_eps,
                        attention=True)
    learned.message.load_state_dict(paper.message.state_dict())
    points = torch.randn(2, G, cfg.point_widths[0])
    near = nearest_guides(batch["dense_uv"], batch["guide_uv"], cfg.neighbours)
    a = paper(batch["dense_uv"], batch["guide_uv"], points, *near)
    b = learned(batch["dense_uv"], batch["guide_uv"], points, *near)
    torch.testing.assert_close(b, a, rtol=1e-5, atol=1e-6)
    weights = learned.features_and_weights(batch["dense_uv"], batch["guide_uv"], points, *near)[1]
    inverse = 1 / (near[0] + cfg.distance_eps)
    torch.testing.assert_close(weights, inverse / inverse.sum(-1, keepdim=True))
    # Starting at zero does not stall it: the scores' last layer gets a gradient.
    (b ** 2).sum().backward()
    assert learned.score.layers[-1].weight.grad.abs().sum() > 0


def test_hair_model_forward_shapes_and_losses(batch, model):
    out = model(batch)
    recon, losses = out.recon, out.losses
    assert recon.guide_low.shape == (2, G, 16, 3) and recon.dense_low.shape == (2, D, 16, 3)
    assert recon.dense_high.shape == (2, D, 32, 3)
    assert recon.density.shape == (2, 2, SMALL.grid, SMALL.grid)
    assert recon.mu.shape == (2, SMALL.latent) and recon.curl.shape == (2, SMALL.curl_latent_size)
    terms = losses.floats()
    assert set(terms) == {"guide_curve", "guide_derivative", "guide_density", "guide_kl",
                          "dense_curve", "dense_derivative", "dense_exact", "dense_density", "guide_face",
                          "dense_face", "curl_shape",
                          "curl_prior",
                          "total"}
    assert all(math.isfinite(v) for v in terms.values())
    assert all(p.dtype == torch.float32 for p in model.parameters())


def test_generate_shapes_and_determinism(model):
    z = torch.randn(2, SMALL.latent, generator=torch.Generator().manual_seed(3))
    a = generate(model, z, 40, 100, torch.Generator().manual_seed(7))
    b = generate(model, z, 40, 100, torch.Generator().manual_seed(7))
    assert a.guide_uv.shape == (2, 40, 2) and a.guide_root.shape == (2, 40, 3)
    assert a.guide_low.shape == (2, 40, 16, 3)
    assert a.dense_root.shape == (2, 100, 3) and a.dense_low.shape == (2, 100, 16, 3)
    assert a.dense_high.shape == (2, 100, 32, 3)
    for name in ("guide_uv", "guide_low", "dense_uv", "dense_low", "dense_high"):
        assert torch.equal(getattr(a, name), getattr(b, name))
    assert a.dense_uv.min() >= 0 and a.dense_uv.max() <= 1
    assert (a.guide_root[..., 1] > 1.5).all()  # on the scalp, not at the origin


# -- structure


def test_guide_branch_is_permutation_equivariant(batch, model):
    perm = torch.randperm(G, generator=torch.Generator().manual_seed(1))
    shuffled = dict(batch)
    for key in ("guide_uv", "guide_root", "guide_low"):
        shuffled[key] = batch[key][:, perm]
    with torch.no_grad():
        a, b = model(batch).recon, model(shuffled).recon
    torch.testing.assert_close(b.mu, a.mu, atol=1e-5, rtol=0)
    torch.testing.assert_close(b.logvar, a.logvar, atol=1e-5, rtol=0)
    torch.testing.assert_close(b.guide_low, a.guide_low[:, perm], atol=1e-5, rtol=0)
    torch.testing.assert_close(b.dense_low, a.dense_low, atol=1e-5, rtol=0)


def test_a_root_decodes_the_same_alone_or_among_a_thousand(batch, model):
    gen = torch.Generator().manual_seed(2)
    with torch.no_grad():
        z = model.encode(batch)[0]
        field, _ = model.decode(z)
        guide_roots = model.roots(batch["guide_uv"], batch["guide_root"])
        guide_features = model.guide_features(field, guide_roots)
        crowd = torch.cat([guide_roots[:, :1], guide_roots[:, :1] + 0.05 * torch.randn(2, 1000, 5, generator=gen)], 1)
        alone = model.curves(model.guide_features(field, crowd[:, :1]))
        among = model.curves(model.guide_features(field, crowd))[:, :1]
        torch.testing.assert_close(alone, among, atol=1e-5, rtol=0)

        dense = lambda roots: model.densify(  # noqa: E731
            field, roots, batch["guide_uv"], guide_features, model.curves(guide_features))[1]
        torch.testing.assert_close(dense(crowd[:, :1]), dense(crowd)[:, :1], atol=1e-5, rtol=0)


def test_nearest_guide_copy_copies_the_nearest_curve(batch):
    query = batch["guide_uv"][:, [5, 9]] + 1e-4
    copied = nearest_guide_copy(query, batch["guide_uv"], batch["guide_low"])
    assert copied.shape == (2, 2, 16, 3)
    assert torch.equal(copied, batch["guide_low"][:, [5, 9]])


def test_a_fresh_guide_blend_starts_at_the_nearest_guide_and_keeps_roots(batch):
    torch.manual_seed(0)
    blend = GuideBlend(point_features=32, features=48, low_points=16, width=32, eps=1e-6)
    query = batch["guide_uv"][:, [5, 9]] + 1e-4  # next to guides 5 and 9, far from the others
    dist, near = nearest_guides(query, batch["guide_uv"], 8)
    points, features = torch.randn(2, G, 32), torch.randn(2, 2, 48)
    low, mean, weights, exact_weights = blend(query, features, batch["guide_uv"], points,
                                              batch["guide_low"], dist, near)
    torch.testing.assert_close(low, batch["guide_low"][:, [5, 9]], atol=1e-3, rtol=0)
    assert torch.equal(low, mean)
    # the weights are what blended the curves: nearly all on the guide next to the query
    assert weights.shape == (2, 2, 8) and torch.equal(weights, exact_weights)
    torch.testing.assert_close(weights.sum(-1), torch.ones(2, 2))
    assert (weights[..., 0] > 0.99).all() and torch.equal(near[..., 0], torch.tensor([[5, 9], [5, 9]]))
    # a learned correction moves the curve, never the root
    torch.nn.init.normal_(blend.correction.layers[-1].weight)
    moved, still, _, _ = blend(query, features, batch["guide_uv"], points, batch["guide_low"], dist, near)
    assert torch.equal(still, mean) and (moved - low).abs().amax() > 1e-2 and torch.equal(moved[..., 0, :], torch.zeros_like(moved[..., 0, :]))


def test_scatter_mean_averages_per_cell_and_marks_occupancy():
    uv = torch.tensor([[[0.1, 0.1], [0.12, 0.11], [0.9, 0.6]]])  # two in cell (0, 0) of a 4x4
    values = torch.tensor([[[1.0], [3.0], [5.0]]])
    grid = scatter_mean(values, uv, 4)  # (1, 2, 4, 4)
    assert grid[0, 0, 0, 0] == 2.0 and grid[0, 0, 2, 3] == 5.0  # row v = 2, column u = 3
    assert grid[0, 1].sum() == 2 and grid[0, 0].sum() == 7.0
    assert cell_index(uv, 4).tolist() == [[0, 0, 11]]
    # bilinear sampling at a cell centre returns that cell's value
    assert sample_grid(grid, torch.tensor([[[0.875, 0.625]]]))[0, 0, 0] == 5.0


# -- losses


def test_kl_is_zero_at_the_prior_and_positive_elsewhere():
    zeros = torch.zeros(3, 16)
    assert kl_divergence(zeros, zeros) == 0
    assert kl_divergence(zeros + 0.5, zeros) > 0 and kl_divergence(zeros, zeros - 1) > 0
    # Free bits: a dimension below the floor counts as the floor and gets no gradient.
    mu = torch.zeros_like(zeros).requires_grad_()
    floored = kl_divergence(mu + 0.1, zeros, free_bits=1.0)
    assert floored.item() == pytest.approx(zeros.shape[-1])
    floored.backward()
    assert mu.grad.abs().sum() == 0
    assert kl_divergence(zeros + 3.0, zeros, free_bits=1.0) == pytest.approx(kl_divergence(zeros + 3.0, zeros))


def test_density_loss_is_zero_for_the_true_histogram(batch):
    p = root_histogram(batch["guide_uv"], 16)
    assert torch.allclose(p.sum(-1), torch.ones(2))
    perfect = torch.log(p + 1e-12).view(2, 16, 16)
    assert density_loss(perfect, batch["guide_uv"]) < 1e-6
    assert density_loss(torch.zeros(2, 16, 16), batch["guide_uv"]) > 0.5


def test_thirty_adam_steps_halve_the_loss(batch):
    torch.manual_seed(0)
    model = HairModel("small").train()
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3)
    losses = []
    for _ in range(30):
        total = model(batch).losses.total
        assert torch.isfinite(total)
        optimiser.zero_grad()
        total.backward()
        optimiser.step()
        losses.append(total.item())
    assert losses[-1] < 0.5 * losses[0], losses


# -- root sampling


def test_root_sampling_only_uses_cells_with_probability():
    probs = torch.zeros(1, 8, 8)
    probs[0, 2, 5], probs[0, 6, 1], probs[0, 7, 7] = 0.7, 0.2, 0.1  # (row v, column u)
    uv = density_roots_torch(probs, 20_000, generator=torch.Generator().manual_seed(0))
    assert uv.shape == (1, 20_000, 2) and uv.dtype == torch.float32
    cells = cell_index(uv, 8)[0]
    counts = torch.bincount(cells, minlength=64).double() / cells.numel()
    torch.testing.assert_close(counts, probs.flatten().double(), atol=0.015, rtol=0)
    assert set(cells.unique().tolist()) == {2 * 8 + 5, 6 * 8 + 1, 7 * 8 + 7}


def test_root_sampling_from_a_peaked_map_and_explicit_uniforms():
    logits = torch.full((2, 16, 16), -30.0)
    logits[0, 3, 4] = logits[1, 10, 12] = 10.0
    uv = density_roots_torch(torch.softmax(logits.flatten(1), -1).view(2, 16, 16), 500,
                      generator=torch.Generator().manual_seed(1))
    assert (cell_index(uv, 16)[0] == 3 * 16 + 4).all() and (cell_index(uv, 16)[1] == 10 * 16 + 12).all()
    # uniform within the cell: u, v cover the cell's width
    u = uv[0, :, 0] * 16 - 4
    assert u.min() < 0.05 and u.max() > 0.95
    # explicit uniforms: cell by inverse cdf, then the position inside it; even a first
    # uniform of 1 (outside [0, 1)) stays in the last cell that has probability
    probs = torch.tensor([[[0.0, 1.0], [0.0, 1.0]]])  # cells 1 and 3 each 1/2
    uniform = torch.tensor([[[0.0, 0.5, 0.5], [0.49, 0.0, 0.0], [0.5, 0.25, 0.75], [1.0, 0.5, 0.5]]],
                           dtype=torch.float64)
    uv = density_roots_torch(probs, uniform=uniform)
    expected = torch.tensor([[[0.75, 0.25], [0.5, 0.0], [0.625, 0.875], [0.75, 0.75]]])
    torch.testing.assert_close(uv, expected)


# -- configurations


def test_configs_and_parameter_counts():
    assert CONFIGS["paper"].grid == 64 and CONFIGS["paper"].latent == 1024
    assert CONFIGS["paper"].conv_widths == (32, 64, 128, 256, 256)
    assert CONFIGS["paper"].point_widths == (32, 32, 64, 128)
    assert get_config("small") is SMALL
    with pytest.raises(KeyError, match="Unknown model config"):
        get_config("huge")
    with pytest.raises(ValueError, match="2 x 2"):
        ModelConfig(grid=48)
    with pytest.raises(ValueError, match="multiple of 8"):
        ModelConfig(strand_code=20)
    torch.manual_seed(0)
    small, paper = count_parameters(HairModel("small")), count_parameters(HairModel("paper"))
    assert 1e6 < small < paper


def test_grid_baseline_is_convolutions_only_at_a_comparable_budget(batch):
    torch.manual_seed(0)
    grid, small = HairModel("grid-baseline"), HairModel("small")
    assert grid.densifier is None and grid.guides.encoder.points is None
    assert grid.guides.decoder.points is None
    ratio = count_parameters(grid.guides) / count_parameters(small.guides)
    assert 0.95 < ratio < 1.05
    out = grid(batch)
    assert out.recon.guide_low.shape == batch["guide_low"].shape
    assert out.recon.dense_high.shape == batch["dense_high"].shape
    assert torch.isfinite(out.losses.total)


def test_seeded_models_are_identical():
    torch.manual_seed(5)
    a = HairModel("small")
    torch.manual_seed(5)
    b = HairModel("small")
    assert all(torch.equal(p, q) for p, q in zip(a.parameters(), b.parameters()))


def test_face_loss_pushes_hair_off_the_face_only_where_the_data_has_none():
    from tress.head.sdf import FACE_BOX
    from tress.models.losses import face_loss

    lo, hi = (torch.tensor(c) for c in FACE_BOX)
    root = torch.tensor([[[0.02, 1.80, 0.10]]])  # the front hairline, a little right of centre
    down = torch.zeros(1, 1, 16, 3)
    down[..., 1] = -torch.linspace(0, 0.15, 16)  # hangs straight down over the eyes
    back = torch.zeros(1, 1, 16, 3)
    back[..., 2] = -torch.linspace(0, 0.15, 16)  # combed back over the crown
    assert not ((root[..., None, :] + back > lo) & (root[..., None, :] + back < hi)).all(-1).any()

    pred = down.clone().requires_grad_()
    loss = face_loss(root, pred, back, 10.0)
    loss.backward()
    assert loss > 0
    assert (pred.grad[..., 0] <= 0).all() and (pred.grad[..., 0] < 0).any()  # descent moves it to +x, the nearer side
    assert face_loss(root, down, down, 10.0) == 0  # a fringe in the data keeps its place
    assert face_loss(root, back, back, 10.0) == 0
