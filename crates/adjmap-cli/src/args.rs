//! Command-line arguments (clap derive). Every subcommand has an example in
//! its `after_help`. Numeric options accept a leading `-` so that a negative
//! value is refused as an invalid value *of that option* (exit 2, naming it)
//! rather than as an unexpected argument.

use adjmap_pipeline::{
    CloudSmoothing, LandmarkRestart, LaplacianOption, Method, OptionValue, PointRecovery, Refine,
};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// The parser of a `MatchOptions` option from its table
/// (`adjmap_pipeline::OptionValue`): the names, aliases and help lines the
/// Python package and the reports use too.
fn named<T: OptionValue + Clone + Send + Sync>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(T::VALUES.iter().map(|v| {
        PossibleValue::new(v.name)
            .aliases(v.aliases.iter().copied())
            .help(v.help)
    }))
    .try_map(|s| T::from_name(&s))
}

/// Shape correspondence with functional maps and their adjoints.
#[derive(Parser, Debug)]
#[command(name = "adjmap", version, about, long_about = None,
    after_help = "Exit codes: 0 ok, 1 bad input (the message names the file and the fix), 2 usage error.\n\
Example:\n  adjmap match a.off b.off -o out --gt-vts a.vts b.vts\n\
See docs/CLI.md for file formats.")]
pub struct Cli {
    /// Print one machine-readable JSON object on stdout instead of text.
    #[arg(long, global = true)]
    pub json: bool,
    /// Worker threads (rayon) for the bases, nearest-neighbour searches and
    /// products; 1 = sequential. Default: every core available to the
    /// process (its CPU affinity / cgroup quota, so a Slurm or Kubernetes
    /// allocation is respected). Results are identical for every value.
    #[arg(long = "threads", global = true, allow_negative_numbers = true)]
    pub threads_arg: Option<usize>,
    /// The thread count in use (`--threads`, or the available cores), set
    /// by `main` after clamping.
    #[arg(skip)]
    pub threads: usize,
    /// Basis cache directory (default `$ADJMAP_CACHE`, else `~/.cache/adjmap`).
    #[arg(long, global = true)]
    pub cache: Option<PathBuf>,
    /// Do not read or write the basis cache.
    #[arg(long, global = true)]
    pub no_cache: bool,
    /// No progress output on stderr.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Progress of `adjmap match` on stderr: `bar` (stage, bar and time
    /// left, redrawn; only on a terminal), `log` (one line per stage with
    /// the time left, for job logs), `off`. `--quiet` and `--json` mean
    /// `off`. The time left comes from a cost model rescaled by the
    /// finished stages (docs/CLI.md).
    #[arg(long, global = true, value_enum, default_value_t = ProgressArg::Bar)]
    pub progress: ProgressArg,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// `--progress`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ProgressArg {
    /// A redrawn bar (terminal only).
    Bar,
    /// One line per stage.
    Log,
    /// Nothing.
    Off,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Compute a pointwise map SRC → TGT (and the functional maps).
    #[command(
        after_help = "Example:\n  adjmap match tr_reg_000.off tr_reg_001.off -o out \\\n      --gt-vts tr_reg_000.vts tr_reg_001.vts --json\n\
Writes out/map.map (adjmap-map header format, SRC → TGT), out/map.vts (1-based),\n\
out/map.txt (0-based), out/C_tgt_to_src.txt, out/C_src_to_tgt.txt, out/summary.json."
    )]
    Match(MatchArgs),
    /// `adjmap match` on every pair of a list: one folder per pair and one
    /// `results.jsonl`; resumable; sharded for job arrays (`--shard I/N`,
    /// Slurm or Kubernetes variables); `adjmap batch merge` joins shards.
    #[command(
        after_help = "Example:\n  adjmap batch pairs.txt -o runs/ --gt-identity\n  sbatch --array=0-9 --wrap 'adjmap batch pairs.txt -o runs/'   # 10 shards\n  adjmap batch merge runs/ -o runs/\npairs.txt: one `SRC TGT [SRC_VTS TGT_VTS]` per line, paths relative to the file\n(with --to-template T: one `SRC [SRC_VTS]` per line). See docs/CLUSTER.md."
    )]
    Batch(Box<BatchArgs>),
    /// Evaluate any pointwise map SRC → TGT against a ground truth.
    #[command(
        after_help = "Example:\n  adjmap eval out/map.map --src a.off --tgt b.off --gt-vts a.vts b.vts --plot curve.svg"
    )]
    Eval(EvalArgs),
    /// Carry a per-vertex function, the vertex colours or the texture coordinates from SRC to TGT.
    #[command(
        after_help = "Example:\n  adjmap transfer out/map.map --src a.ply --tgt b.off --function f.txt -o b_colored.ply\n  adjmap transfer out/map.map --src a.obj --tgt b.obj --uv --texture skin.png -o b_textured.obj"
    )]
    Transfer(TransferArgs),
    /// Render a mesh (optionally coloured by a per-vertex field) to PNG.
    #[command(
        after_help = "Example:\n  adjmap render b.off --field f.txt --view side --up z -o b.png"
    )]
    Render(RenderArgs),
    /// Algorithm 1 (highlighting deformations) on a collection manifest.
    #[command(
        after_help = "Example:\n  adjmap highlight collection.json -o figures/\n\
The manifest is JSON: {\"shapes\": [\"a.off\", ...], \"correspondence\": \"identity\"} (see docs/CLI.md)."
    )]
    Highlight(HighlightArgs),
    /// Compute (and cache) a Laplace–Beltrami basis and print its spectrum.
    #[command(after_help = "Example:\n  adjmap basis tr_reg_000.off -k 100 --json")]
    Basis(BasisArgs),
    /// Report mesh defects; `--fix` writes a cleaned mesh and the re-indexing.
    #[command(
        after_help = "Example:\n  adjmap validate scan.off\n  adjmap validate scan.off --fix -o clean/"
    )]
    Validate(ValidateArgs),
}

/// Ground truth options shared by `match` and `eval`.
#[derive(Args, Debug, Clone)]
pub struct GtArgs {
    /// Ground-truth map file SRC → TGT (adjmap-map, .vts 1-based or 0-based plain).
    #[arg(long, conflicts_with = "gt_vts")]
    pub gt: Option<PathBuf>,
    /// Ground truth as two `.vts` files (1-based) into a common template: SRC.vts TGT.vts.
    #[arg(long, num_args = 2, value_names = ["SRC_VTS", "TGT_VTS"], conflicts_with = "gt_identity")]
    pub gt_vts: Option<Vec<PathBuf>>,
    /// Ground truth is the identity (SRC and TGT share connectivity, e.g. FAUST originals).
    #[arg(long, conflicts_with = "gt")]
    pub gt_identity: bool,
    /// Evaluated source vertices (farthest-point samples); 0 = every ground-truth vertex.
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true)]
    pub samples: usize,
}

/// `adjmap match`.
#[derive(Args, Debug)]
pub struct MatchArgs {
    /// Source mesh or point cloud (OFF, OBJ, PLY, glTF, XYZ; a file without
    /// faces is a point cloud).
    pub src: PathBuf,
    /// Target mesh or point cloud.
    pub tgt: PathBuf,
    /// Output directory (created).
    #[arg(short, long)]
    pub out: PathBuf,
    /// Everything but the two meshes and the output folder.
    #[command(flatten)]
    pub opts: MatchOpts,
}

/// The options of `adjmap match` (shared with `adjmap batch`).
#[derive(Args, Debug, Clone)]
pub struct MatchOpts {
    /// Estimator of the initial map (see docs/CLI.md for measurements).
    #[arg(long, value_parser = named::<Method>(), default_value = "adjoint")]
    pub method: Method,
    /// Refinement of the initial map.
    #[arg(long, value_parser = named::<Refine>(), default_value = "zoomout")]
    pub refine: Refine,
    /// Pointwise recovery (used with refine icp/none; ZoomOut recovers by NN).
    #[arg(long, value_parser = named::<PointRecovery>(), default_value = "nn")]
    pub recovery: PointRecovery,
    /// Size of the initial estimate k_init × k_init.
    #[arg(long, default_value_t = 20, allow_negative_numbers = true)]
    pub k_init: usize,
    /// ZoomOut target size k_final × k_final.
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    pub k_final: usize,
    /// Farthest-point samples per shape used by ZoomOut (0 = all vertices).
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true)]
    pub zoomout_samples: usize,
    /// Laplacian of the eigenbases.
    #[arg(long, value_parser = named::<LaplacianOption>(), default_value = "auto")]
    pub laplacian: LaplacianOption,
    /// Denoising of point clouds before their Laplacian: `mls` moves each
    /// point onto the least-squares quadric of its 30 nearest neighbours
    /// (the map still indexes the points as given); `none` (default) uses
    /// them as is. See docs/CLI.md for what it does and does not fix.
    #[arg(long, value_parser = named::<CloudSmoothing>(), default_value = "none")]
    pub cloud_smoothing: CloudSmoothing,
    /// Landmark pairs: text file with lines `src_vertex tgt_vertex` (0-based).
    #[arg(long)]
    pub landmarks: Option<PathBuf>,
    /// With --landmarks: ZoomOut again at every vertex from 40 to 50 with
    /// the adjoint embedding, for non-isometric pairs. `auto` (default):
    /// when the map's conformality gap says the pair is not isometric
    /// (docs/BENCHMARKS.md "Landmarks on non-isometric pairs").
    #[arg(long, value_parser = named::<LandmarkRestart>(), default_value = "auto")]
    pub landmark_restart: LandmarkRestart,
    /// Up axis of the meshes for the pictures.
    #[arg(long, value_enum, default_value = "y")]
    pub up: UpArg,
    /// Do not write correspondence.png and the coloured PLYs.
    #[arg(long)]
    pub no_pictures: bool,
    /// Ground truth (optional, for evaluation).
    #[command(flatten)]
    pub gt: GtArgs,
}

/// `adjmap batch`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BatchArgs {
    /// `adjmap batch merge DIR… -o OUT`.
    #[command(subcommand)]
    pub merge: Option<BatchCommand>,
    /// Pairs file: `SRC TGT [SRC_VTS TGT_VTS]` per line (`#` comments;
    /// paths relative to the file; no spaces in paths).
    #[arg(required = true)]
    pub pairs: Option<PathBuf>,
    /// Output directory: one folder per pair and the results table.
    #[arg(short, long, required = true)]
    pub out: Option<PathBuf>,
    /// Match every listed shape (one `SRC [SRC_VTS]` per line) to this target.
    #[arg(long)]
    pub to_template: Option<PathBuf>,
    /// Ground truth `.vts` of the template (with `--to-template` and per-line SRC_VTS).
    #[arg(long, requires = "to_template")]
    pub template_vts: Option<PathBuf>,
    /// Run only slice `I/N` (0-based) of the pairs; default: the Slurm array
    /// or Kubernetes Indexed Job variables, else all pairs.
    #[arg(long)]
    pub shard: Option<String>,
    /// The `adjmap match` options, applied to every pair.
    #[command(flatten)]
    pub opts: MatchOpts,
}

/// Subcommands of `adjmap batch`.
#[derive(Subcommand, Debug)]
pub enum BatchCommand {
    /// Join the results of shard runs into `OUT/results.jsonl` (same bytes as one unsharded run).
    Merge(MergeArgs),
}

/// `adjmap batch merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Batch output folders (each with `results*.jsonl`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder of the merged `results.jsonl`.
    #[arg(short, long)]
    pub out: PathBuf,
}

/// `adjmap eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The map SRC → TGT (adjmap-map, .vts 1-based or 0-based plain text).
    pub map: PathBuf,
    /// Source mesh.
    #[arg(long)]
    pub src: PathBuf,
    /// Target mesh.
    #[arg(long)]
    pub tgt: PathBuf,
    /// Ground truth.
    #[command(flatten)]
    pub gt: GtArgs,
    /// Symmetric ground truth of TGT (`TGT.sym.vts`, 1-based, same template
    /// order as the second `--gt-vts` file): adds the symmetric error, the
    /// symmetry-tolerant error and the flip verdict. Needs `--gt-vts`.
    #[arg(long)]
    pub sym_vts: Option<PathBuf>,
    /// Accuracy curve output (`.svg` or `.png`).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `adjmap transfer`.
#[derive(Args, Debug)]
pub struct TransferArgs {
    /// The map: SRC → TGT (as written by `adjmap match SRC TGT`), or TGT → SRC.
    pub map: PathBuf,
    /// Source mesh (carries the function or colours).
    #[arg(long)]
    pub src: PathBuf,
    /// Target mesh.
    #[arg(long)]
    pub tgt: PathBuf,
    /// Per-vertex function on SRC (text, one value per line); without it the SRC vertex colours are carried.
    #[arg(long)]
    pub function: Option<PathBuf>,
    /// Carry SRC's per-vertex texture coordinates (OBJ `vt`, glTF `TEXCOORD_0`, PLY `u v`) instead of colours.
    #[arg(long, conflicts_with = "function")]
    pub uv: bool,
    /// With `--uv` and an `.obj` output: image to reference from a written `<out>.mtl` (map_Kd).
    #[arg(long, requires = "uv")]
    pub texture: Option<PathBuf>,
    /// The map file is TGT → SRC (needed only when both meshes have the same vertex count).
    #[arg(long)]
    pub map_is_tgt_to_src: bool,
    /// Output mesh (`.ply`, `.gltf`, `.glb`; `.obj` too with `--uv`); with `--function` the values are also written to `<out>.values.txt`.
    #[arg(short, long)]
    pub out: PathBuf,
}

/// Camera preset.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum ViewArg {
    /// Looking along −z.
    Front,
    /// Looking along +z.
    Back,
    /// From +x.
    Side,
}

/// Up axis.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum UpArg {
    /// +y.
    Y,
    /// +z.
    Z,
}

/// `adjmap render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Mesh.
    pub mesh: PathBuf,
    /// Per-vertex scalar field (text, one value per line).
    #[arg(long)]
    pub field: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long)]
    pub out: PathBuf,
    /// Camera preset.
    #[arg(long, value_enum, default_value = "front")]
    pub view: ViewArg,
    /// Up axis.
    #[arg(long, value_enum, default_value = "y")]
    pub up: UpArg,
    /// Image size in pixels (square).
    #[arg(long, default_value_t = 512, allow_negative_numbers = true)]
    pub size: u32,
}

/// `adjmap highlight`.
#[derive(Args, Debug)]
pub struct HighlightArgs {
    /// Collection manifest (JSON).
    pub manifest: PathBuf,
    /// Output directory.
    #[arg(short, long)]
    pub out: PathBuf,
}

/// `adjmap basis`.
#[derive(Args, Debug)]
pub struct BasisArgs {
    /// Mesh or point cloud.
    pub mesh: PathBuf,
    /// Number of eigenpairs.
    #[arg(short, long, default_value_t = 100, allow_negative_numbers = true)]
    pub k: usize,
    /// Laplacian.
    #[arg(long, value_parser = named::<LaplacianOption>(), default_value = "auto")]
    pub laplacian: LaplacianOption,
    /// Denoising of a point cloud (as `adjmap match --cloud-smoothing`).
    #[arg(long, value_parser = named::<CloudSmoothing>(), default_value = "none")]
    pub cloud_smoothing: CloudSmoothing,
}

/// `adjmap validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Meshes.
    #[arg(required = true)]
    pub meshes: Vec<PathBuf>,
    /// Write a cleaned mesh (`<name>.clean.<ext>`) and its re-indexing (`<name>.reindex.txt`).
    #[arg(long)]
    pub fix: bool,
    /// Output directory for `--fix` (default: next to the input).
    #[arg(short, long)]
    pub out: Option<PathBuf>,
}
