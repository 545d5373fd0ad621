//! LAMMPS through its C library interface, loaded at run time (issue 15).
//!
//! capdem has no link-time dependency on LAMMPS: [`Lammps::open`] finds `liblammps.so` (the
//! `CAPDEM_LAMMPS_LIB` environment variable, else the project-local `.reference/lammps/lib/`
//! that `scripts/ensure-lammps.sh` fills), opens it with `libloading`, and resolves only the C
//! functions below (LAMMPS manual, "C library interface": `library.h`). One process, one
//! thread, no MPI (`lammps_open_no_mpi`). Every command goes through [`Lammps::command`],
//! which returns LAMMPS's own error text on failure.

use std::ffi::{CStr, CString, c_char, c_double, c_int, c_void};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Environment variable naming the library file.
pub const LIB_ENV: &str = "CAPDEM_LAMMPS_LIB";

/// Why LAMMPS could not be used.
#[derive(Debug, Error)]
pub enum LammpsError {
    /// No library file at the path.
    #[error(
        "LAMMPS library not found at {path}: run scripts/ensure-lammps.sh, or set {LIB_ENV} to a liblammps.so with the GRANULAR package"
    )]
    NotFound {
        /// Where it was looked for.
        path: PathBuf,
    },
    /// The file exists but the dynamic loader refused it.
    #[error(
        "cannot load the LAMMPS library {path}: {message} (scripts/ensure-lammps.sh installs it and its MPICH runtime; without root, put its lib folder on LD_LIBRARY_PATH)"
    )]
    Load {
        /// The library file.
        path: PathBuf,
        /// The loader's message.
        message: String,
    },
    /// The library lacks a function of LAMMPS's C interface.
    #[error("LAMMPS library {path} lacks the C function {symbol}: {message}")]
    Symbol {
        /// The library file.
        path: PathBuf,
        /// The missing function.
        symbol: &'static str,
        /// The loader's message.
        message: String,
    },
    /// `lammps_open_no_mpi` returned null.
    #[error("LAMMPS could not be started (lammps_open_no_mpi returned null)")]
    Open,
    /// LAMMPS reported an error on a command.
    #[error("LAMMPS refused `{command}`: {message}")]
    Command {
        /// The command (or block of commands) given.
        command: String,
        /// LAMMPS's error message.
        message: String,
    },
    /// A scene or a value read back that capdem cannot map or use.
    #[error("LAMMPS: {0}")]
    Data(String),
    /// The scene cannot be mapped onto LAMMPS.
    #[error("LAMMPS: {0}")]
    Mapping(#[from] super::mapping::MappingError),
}

type OpenNoMpi = unsafe extern "C" fn(c_int, *mut *mut c_char, *mut *mut c_void) -> *mut c_void;
type Close = unsafe extern "C" fn(*mut c_void);
type Version = unsafe extern "C" fn(*mut c_void) -> c_int;
type Command = unsafe extern "C" fn(*mut c_void, *const c_char) -> *mut c_char;
type CommandsString = unsafe extern "C" fn(*mut c_void, *const c_char);
type ExtractAtom = unsafe extern "C" fn(*mut c_void, *const c_char) -> *mut c_void;
type GatherAtoms = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, c_int, *mut c_void);
type GetNatoms = unsafe extern "C" fn(*mut c_void) -> c_double;
type HasError = unsafe extern "C" fn(*mut c_void) -> c_int;
type LastError = unsafe extern "C" fn(*mut c_void, *mut c_char, c_int) -> c_int;
type ExtractCompute = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, c_int) -> *mut c_void;
type ExtractFix =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, c_int, c_int, c_int) -> *mut c_void;
type ExtractSetting = unsafe extern "C" fn(*mut c_void, *const c_char) -> c_int;

/// `library.h` constants: data styles and types of `lammps_extract_compute/fix`.
const STYLE_ATOM: c_int = 1;
const STYLE_LOCAL: c_int = 2;
const TYPE_ARRAY: c_int = 2;
const SIZE_ROWS: c_int = 4;
/// `lammps_gather_atoms` element types.
const GATHER_DOUBLE: c_int = 1;

/// The resolved C functions (kept with the library that owns them).
struct Api {
    open_no_mpi: OpenNoMpi,
    close: Close,
    version: Version,
    command: Command,
    commands_string: CommandsString,
    extract_atom: ExtractAtom,
    gather_atoms: GatherAtoms,
    get_natoms: GetNatoms,
    has_error: HasError,
    last_error: LastError,
    extract_compute: ExtractCompute,
    extract_fix: ExtractFix,
    extract_setting: ExtractSetting,
}

/// Where the library is looked for: `CAPDEM_LAMMPS_LIB`, else `.reference/lammps/lib/liblammps.so`
/// under the current directory, else under the source tree capdem was built from.
pub fn library_path() -> PathBuf {
    if let Some(p) = std::env::var_os(LIB_ENV) {
        return PathBuf::from(p);
    }
    let local = Path::new(".reference/lammps/lib/liblammps.so");
    if local.exists() {
        return local.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join(local)
}

/// One LAMMPS instance; closed when dropped.
pub struct Lammps {
    handle: *mut c_void,
    api: Api,
    path: PathBuf,
    // Last: dropped after `handle` is closed.
    _lib: libloading::Library,
}

impl Lammps {
    /// Loads the library from [`library_path`] and opens an instance without MPI, with no
    /// log file and no screen output.
    pub fn open() -> Result<Self, LammpsError> {
        Self::open_at(&library_path())
    }

    /// As [`Self::open`], with the library at `path`.
    pub fn open_at(path: &Path) -> Result<Self, LammpsError> {
        if !path.exists() {
            return Err(LammpsError::NotFound {
                path: path.to_path_buf(),
            });
        }
        // The wheel's library finds its bundled libraries relative to its own folder ($ORIGIN):
        // open the file itself, not a link to it.
        let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        // SAFETY: loading a shared library runs its initialisers; liblammps.so's are LAMMPS's
        // static registrations, which have no preconditions.
        let lib = unsafe { libloading::Library::new(&real) }.map_err(|e| LammpsError::Load {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        macro_rules! sym {
            ($name:literal, $ty:ty) => {{
                // SAFETY: the signature is the one `library.h` declares for this name.
                let s: libloading::Symbol<$ty> = unsafe {
                    lib.get(concat!($name, "\0").as_bytes())
                }
                .map_err(|e| LammpsError::Symbol {
                    path: path.to_path_buf(),
                    symbol: $name,
                    message: e.to_string(),
                })?;
                *s
            }};
        }
        let api = Api {
            open_no_mpi: sym!("lammps_open_no_mpi", OpenNoMpi),
            close: sym!("lammps_close", Close),
            version: sym!("lammps_version", Version),
            command: sym!("lammps_command", Command),
            commands_string: sym!("lammps_commands_string", CommandsString),
            extract_atom: sym!("lammps_extract_atom", ExtractAtom),
            gather_atoms: sym!("lammps_gather_atoms", GatherAtoms),
            get_natoms: sym!("lammps_get_natoms", GetNatoms),
            has_error: sym!("lammps_has_error", HasError),
            last_error: sym!("lammps_get_last_error_message", LastError),
            extract_compute: sym!("lammps_extract_compute", ExtractCompute),
            extract_fix: sym!("lammps_extract_fix", ExtractFix),
            extract_setting: sym!("lammps_extract_setting", ExtractSetting),
        };
        let args: Vec<CString> = ["capdem", "-log", "none", "-screen", "none", "-nocite"]
            .iter()
            .map(|s| CString::new(*s).expect("no NUL"))
            .collect();
        let mut argv: Vec<*mut c_char> = args.iter().map(|s| s.as_ptr() as *mut c_char).collect();
        argv.push(std::ptr::null_mut());
        // SAFETY: argv is a NULL-terminated array of NUL-terminated strings that outlive the call.
        let handle = unsafe {
            (api.open_no_mpi)(
                (argv.len() - 1) as c_int,
                argv.as_mut_ptr(),
                std::ptr::null_mut(),
            )
        };
        if handle.is_null() {
            return Err(LammpsError::Open);
        }
        let lmp = Lammps {
            handle,
            api,
            path: path.to_path_buf(),
            _lib: lib,
        };
        lmp.check("lammps_open_no_mpi")?;
        Ok(lmp)
    }

    /// The library file in use.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// LAMMPS's version as YYYYMMDD.
    pub fn version(&self) -> i32 {
        // SAFETY: valid handle.
        unsafe { (self.api.version)(self.handle) }
    }

    /// Clears and returns LAMMPS's pending error as `Err`, if any.
    fn check(&self, command: &str) -> Result<(), LammpsError> {
        // SAFETY: valid handle.
        if unsafe { (self.api.has_error)(self.handle) } == 0 {
            return Ok(());
        }
        let mut buf = vec![0 as c_char; 4096];
        // SAFETY: buf has the length passed; LAMMPS NUL-terminates within it.
        unsafe { (self.api.last_error)(self.handle, buf.as_mut_ptr(), buf.len() as c_int) };
        // SAFETY: NUL-terminated by LAMMPS (the buffer was zeroed).
        let message = unsafe { CStr::from_ptr(buf.as_ptr()) }
            .to_string_lossy()
            .trim()
            .to_string();
        Err(LammpsError::Command {
            command: command.chars().take(200).collect(),
            message,
        })
    }

    /// Runs one input line.
    pub fn command(&mut self, line: &str) -> Result<(), LammpsError> {
        let c = CString::new(line).map_err(|_| LammpsError::Data("command contains NUL".into()))?;
        // SAFETY: valid handle and NUL-terminated string.
        unsafe { (self.api.command)(self.handle, c.as_ptr()) };
        self.check(line)
    }

    /// Runs several input lines (newline-separated) as one block.
    pub fn commands(&mut self, text: &str) -> Result<(), LammpsError> {
        let c = CString::new(text).map_err(|_| LammpsError::Data("commands contain NUL".into()))?;
        // SAFETY: valid handle and NUL-terminated string.
        unsafe { (self.api.commands_string)(self.handle, c.as_ptr()) };
        self.check(text)
    }

    /// Number of atoms.
    pub fn natoms(&self) -> usize {
        // SAFETY: valid handle.
        unsafe { (self.api.get_natoms)(self.handle) as usize }
    }

    /// Number of atoms owned by this (the only) process.
    fn nlocal(&self) -> usize {
        let name = CString::new("nlocal").expect("no NUL");
        // SAFETY: valid handle and name.
        unsafe { (self.api.extract_setting)(self.handle, name.as_ptr()) }.max(0) as usize
    }

    /// A per-atom double property gathered in atom-ID order (`count` values per atom).
    fn gather_f64(&mut self, name: &str, count: usize) -> Result<Vec<f64>, LammpsError> {
        let n = self.natoms();
        let mut out = vec![f64::NAN; n * count];
        let c = CString::new(name).expect("no NUL");
        // SAFETY: out holds natoms × count doubles, as lammps_gather_atoms writes.
        unsafe {
            (self.api.gather_atoms)(
                self.handle,
                c.as_ptr(),
                GATHER_DOUBLE,
                count as c_int,
                out.as_mut_ptr() as *mut c_void,
            )
        };
        self.check(&format!("lammps_gather_atoms {name}"))?;
        if out.iter().any(|v| v.is_nan()) && n > 0 {
            return Err(LammpsError::Data(format!(
                "lammps_gather_atoms({name}) left values unset (atom IDs not 1..N?)"
            )));
        }
        Ok(out)
    }

    fn gather_vec3(&mut self, name: &str) -> Result<Vec<[f64; 3]>, LammpsError> {
        Ok(self
            .gather_f64(name, 3)?
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect())
    }

    /// Positions \[m\], in atom-ID order.
    pub fn positions(&mut self) -> Result<Vec<[f64; 3]>, LammpsError> {
        self.gather_vec3("x")
    }
    /// Velocities [m/s], in atom-ID order.
    pub fn velocities(&mut self) -> Result<Vec<[f64; 3]>, LammpsError> {
        self.gather_vec3("v")
    }
    /// Angular velocities [rad/s], in atom-ID order.
    pub fn angular_velocities(&mut self) -> Result<Vec<[f64; 3]>, LammpsError> {
        self.gather_vec3("omega")
    }
    /// Forces \[N\] of the last force evaluation, in atom-ID order.
    pub fn forces(&mut self) -> Result<Vec<[f64; 3]>, LammpsError> {
        self.gather_vec3("f")
    }
    /// Torques [N m] of the last force evaluation, in atom-ID order.
    pub fn torques(&mut self) -> Result<Vec<[f64; 3]>, LammpsError> {
        self.gather_vec3("torque")
    }
    /// Radii \[m\], in atom-ID order.
    pub fn radii(&mut self) -> Result<Vec<f64>, LammpsError> {
        self.gather_f64("radius", 1)
    }

    /// Atom IDs of the local atoms, in LAMMPS's storage order.
    fn local_ids(&mut self) -> Result<Vec<i32>, LammpsError> {
        let n = self.nlocal();
        let name = CString::new("id").expect("no NUL");
        // SAFETY: valid handle; "id" is an int per-atom vector of nlocal (+ghost) entries.
        let ptr = unsafe { (self.api.extract_atom)(self.handle, name.as_ptr()) } as *const i32;
        if ptr.is_null() {
            return Err(LammpsError::Data(
                "lammps_extract_atom(id) returned null".into(),
            ));
        }
        // SAFETY: at least nlocal entries.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) }.to_vec())
    }

    /// Rows of a local compute array (e.g. `compute property/local` or `pair/local`), `cols`
    /// columns each.
    pub fn compute_local(&mut self, id: &str, cols: usize) -> Result<Vec<Vec<f64>>, LammpsError> {
        let c = CString::new(id).expect("no NUL");
        // SAFETY: valid handle; the size query returns a pointer to an int.
        let rows_ptr =
            unsafe { (self.api.extract_compute)(self.handle, c.as_ptr(), STYLE_LOCAL, SIZE_ROWS) }
                as *const c_int;
        self.check(&format!("lammps_extract_compute {id}"))?;
        if rows_ptr.is_null() {
            return Err(LammpsError::Data(format!("compute {id}: no local rows")));
        }
        // SAFETY: non-null pointer to the row count.
        let rows = unsafe { *rows_ptr }.max(0) as usize;
        if rows == 0 {
            return Ok(Vec::new());
        }
        // SAFETY: as above; a local array is double** with `rows` rows.
        let data =
            unsafe { (self.api.extract_compute)(self.handle, c.as_ptr(), STYLE_LOCAL, TYPE_ARRAY) }
                as *const *const f64;
        if data.is_null() {
            return Err(LammpsError::Data(format!("compute {id}: no local array")));
        }
        let mut out = Vec::with_capacity(rows);
        for r in 0..rows {
            // SAFETY: row r of `cols` doubles.
            let row = unsafe { std::slice::from_raw_parts(*data.add(r), cols) };
            out.push(row.to_vec());
        }
        Ok(out)
    }

    /// Column `col` of a per-atom fix array, in atom-ID order (1-based IDs 1..N).
    pub fn fix_atom_column(&mut self, id: &str, col: usize) -> Result<Vec<f64>, LammpsError> {
        let ids = self.local_ids()?;
        let c = CString::new(id).expect("no NUL");
        // SAFETY: valid handle; a per-atom array fix returns double** with nlocal rows.
        let data = unsafe {
            (self.api.extract_fix)(self.handle, c.as_ptr(), STYLE_ATOM, TYPE_ARRAY, 0, 0)
        } as *const *const f64;
        self.check(&format!("lammps_extract_fix {id}"))?;
        if data.is_null() {
            return Err(LammpsError::Data(format!("fix {id}: no per-atom array")));
        }
        let mut out = vec![f64::NAN; self.natoms()];
        for (k, &tag) in ids.iter().enumerate() {
            // SAFETY: row k exists for every local atom and has more than `col` columns.
            let v = unsafe { *(*data.add(k)).add(col) };
            let slot = (tag as usize)
                .checked_sub(1)
                .filter(|&s| s < out.len())
                .ok_or_else(|| {
                    LammpsError::Data(format!("atom ID {tag} outside 1..{}", out.len()))
                })?;
            out[slot] = v;
        }
        Ok(out)
    }

    /// Particle–particle pairs listed by a `compute property/local patom1 patom2`, as 0-based
    /// atom indices (ID − 1).
    pub fn local_pairs(&mut self, id: &str) -> Result<Vec<(u32, u32)>, LammpsError> {
        Ok(self
            .compute_local(id, 2)?
            .into_iter()
            .map(|r| {
                (
                    (r[0] as u32).saturating_sub(1),
                    (r[1] as u32).saturating_sub(1),
                )
            })
            .collect())
    }
}

impl Drop for Lammps {
    fn drop(&mut self) {
        // SAFETY: the handle came from lammps_open_no_mpi and is closed once.
        unsafe { (self.api.close)(self.handle) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_library_is_a_clear_error() {
        let err = Lammps::open_at(Path::new("/nonexistent/liblammps.so"))
            .err()
            .expect("must fail");
        let text = err.to_string();
        assert!(text.contains("/nonexistent/liblammps.so"), "{text}");
        assert!(text.contains("ensure-lammps.sh"), "{text}");
    }
}
