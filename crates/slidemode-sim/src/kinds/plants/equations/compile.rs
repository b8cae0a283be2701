//! From parsed expressions to a [`Program`]: names resolved, subexpressions of constants
//! folded, identical instructions merged.
//!
//! Parameters are constants of a built plant, so `m*g*l` is folded into one number when the
//! plant is built: a run pays for what depends on `t`, `x`, `u` and `w` only. Folding computes
//! with the same functions ([`apply`]) the evaluation would use, so a folded value has the bits
//! the unfolded one would have had. The folded constants are the plant's *pool*; the
//! instructions do not depend on the parameters' values unless a condition on parameters alone
//! chose a branch, so the runs of a sweep over a parameter share their instructions and the
//! lockstep runs them in lanes with one pool per lane.

use std::collections::HashMap;

use super::program::{apply, Instruction, Op, Program};
use super::syntax::{Binary, Function, NodeKind, Tree};

/// What a name means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Symbol {
    /// Time `t`.
    Time,
    /// State `i`.
    State(usize),
    /// Input `i`.
    Input(usize),
    /// Disturbance `i`.
    Disturbance(usize),
    /// A parameter's value or `pi`.
    Constant(f64),
}

/// The names an expression may use, in the order errors list them, and the names it may not
/// use here with the reason.
#[derive(Debug, Clone, Default)]
pub struct Scope {
    /// Usable names.
    pub names: Vec<(String, Symbol)>,
    /// Known names this expression may not read, and why.
    pub refused: Vec<(String, String)>,
}

/// An error in expression `expression` at `column`.
#[derive(Debug, Clone, PartialEq)]
pub struct CompileError {
    /// Which expression (index into the list given to [`compile`]).
    pub expression: usize,
    /// 1-based column.
    pub column: usize,
    /// Why.
    pub message: String,
}

/// Where an operand is, before the slots are numbered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Ref {
    Input(u32),
    Constant(u32),
    Temporary(u32),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Known(f64),
    At(Ref),
}

struct Builder {
    dims: [usize; 3],
    pool: Vec<f64>,
    pooled: HashMap<u64, u32>,
    code: Vec<(Op, [Ref; 3])>,
    merged: HashMap<(Op, [Ref; 3]), u32>,
    origins: Vec<(usize, usize)>,
}

impl Builder {
    fn constant(&mut self, v: f64) -> Ref {
        let next = self.pool.len() as u32;
        let k = *self.pooled.entry(v.to_bits()).or_insert(next);
        if k == next {
            self.pool.push(v);
        }
        Ref::Constant(k)
    }

    fn at(&mut self, v: Value) -> Ref {
        match v {
            Value::Known(c) => self.constant(c),
            Value::At(r) => r,
        }
    }

    fn instruction(&mut self, op: Op, args: &[Value], origin: (usize, usize)) -> Value {
        let mut refs = [Ref::Input(0); 3];
        for (slot, a) in refs.iter_mut().zip(args) {
            *slot = self.at(*a);
        }
        for k in args.len()..3 {
            refs[k] = refs[0];
        }
        let next = self.code.len() as u32;
        let k = *self.merged.entry((op, refs)).or_insert(next);
        if k == next {
            self.code.push((op, refs));
            self.origins.push(origin);
        }
        Value::At(Ref::Temporary(k))
    }

    fn input(&self, symbol: Symbol) -> Value {
        let [n, m, _] = self.dims;
        Value::At(Ref::Input(match symbol {
            Symbol::Time => 0,
            Symbol::State(i) => 1 + i as u32,
            Symbol::Input(i) => (1 + n + i) as u32,
            Symbol::Disturbance(i) => (1 + n + m + i) as u32,
            Symbol::Constant(c) => return Value::Known(c),
        }))
    }
}

fn op_of(b: Binary) -> Op {
    match b {
        Binary::Add => Op::Add,
        Binary::Sub => Op::Sub,
        Binary::Mul => Op::Mul,
        Binary::Div => Op::Div,
        Binary::Pow => Op::Pow,
        Binary::Lt => Op::Lt,
        Binary::Le => Op::Le,
        Binary::Gt => Op::Gt,
        Binary::Ge => Op::Ge,
        Binary::Eq => Op::Eq,
        Binary::Ne => Op::Ne,
    }
}

fn function_op(f: Function) -> Op {
    match f {
        Function::Sin => Op::Sin,
        Function::Cos => Op::Cos,
        Function::Tan => Op::Tan,
        Function::Asin => Op::Asin,
        Function::Acos => Op::Acos,
        Function::Atan => Op::Atan,
        Function::Atan2 => Op::Atan2,
        Function::Sinh => Op::Sinh,
        Function::Cosh => Op::Cosh,
        Function::Tanh => Op::Tanh,
        Function::Exp => Op::Exp,
        Function::Ln => Op::Ln,
        Function::Log10 => Op::Log10,
        Function::Sqrt => Op::Sqrt,
        Function::Abs => Op::Abs,
        Function::Sign => Op::Sign,
        Function::Sat => Op::Sat,
        Function::Sig => Op::Sig,
        Function::Min => Op::Min,
        Function::Max => Op::Max,
        Function::Clamp => Op::Clamp,
        Function::If => Op::If,
    }
}

/// Compiles `trees` (one value each) over `dims = [n, m, q]` inputs, the names of `scope`.
/// Returns the program and its constant pool.
pub fn compile(
    trees: &[Tree],
    scope: &Scope,
    dims: [usize; 3],
) -> Result<(Program, Vec<f64>), CompileError> {
    let mut b = Builder {
        dims,
        pool: Vec::new(),
        pooled: HashMap::new(),
        code: Vec::new(),
        merged: HashMap::new(),
        origins: Vec::new(),
    };
    let lookup: HashMap<&str, Symbol> = scope.names.iter().map(|(n, s)| (n.as_str(), *s)).collect();
    let mut results = Vec::with_capacity(trees.len());
    for (e, tree) in trees.iter().enumerate() {
        let fail = |column: usize, message: String| CompileError {
            expression: e,
            column,
            message,
        };
        let mut values: Vec<Value> = Vec::with_capacity(tree.nodes.len());
        for node in &tree.nodes {
            let origin = (e, node.column);
            let value = match &node.kind {
                NodeKind::Number(v) => Value::Known(*v),
                NodeKind::Name(name) => {
                    let Some(symbol) = lookup.get(name.as_str()).copied() else {
                        if let Some((_, why)) = scope.refused.iter().find(|(n, _)| n == name) {
                            return Err(fail(node.column, format!("'{name}' cannot be read here: {why}")));
                        }
                        let known: Vec<&str> = scope.names.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(fail(
                            node.column,
                            format!("unknown symbol '{name}'; known: {}", known.join(", ")),
                        ));
                    };
                    b.input(symbol)
                }
                NodeKind::Neg(a) => folded_or(&mut b, Op::Neg, &[values[*a]], origin),
                NodeKind::Binary(op, l, r) => {
                    let (l, r) = (values[*l], values[*r]);
                    if *op == Binary::Div && r == Value::Known(0.0) {
                        return Err(fail(node.column, "division by zero (the divisor is the constant 0)".into()));
                    }
                    folded_or(&mut b, op_of(*op), &[l, r], origin)
                }
                NodeKind::Call(f, args) => {
                    let args: Vec<Value> = args.iter().map(|a| values[*a]).collect();
                    let op = function_op(*f);
                    if op == Op::If {
                        if let Value::Known(c) = args[0] {
                            // A condition on constants chooses its branch when the plant is built.
                            values.push(if c != 0.0 { args[1] } else { args[2] });
                            continue;
                        }
                    }
                    folded_or(&mut b, op, &args, origin)
                }
            };
            if let Value::Known(v) = value {
                if !v.is_finite() {
                    return Err(fail(
                        node.column,
                        format!(
                            "this part evaluates to {v} from constants alone (with the \
                             parameters given); it must be finite"
                        ),
                    ));
                }
            }
            values.push(value);
        }
        let root = *values.last().expect("a parsed expression has a node");
        results.push(b.at(root));
    }
    let (code, origins, results) = fuse(b.code, b.origins, results);
    // Number the slots: [t | x | u | w | pool | temporaries].
    let first_constant = 1 + dims.iter().sum::<usize>() as u32;
    let first_temporary = first_constant + b.pool.len() as u32;
    let slot = |r: Ref| match r {
        Ref::Input(i) => i,
        Ref::Constant(k) => first_constant + k,
        Ref::Temporary(k) => first_temporary + k,
    };
    let program = Program {
        dims,
        constants: b.pool.len(),
        code: code
            .iter()
            .map(|(op, args)| Instruction {
                op: *op,
                args: args.map(slot),
            })
            .collect(),
        results: results.into_iter().map(slot).collect(),
        origins,
    };
    Ok((program, b.pool))
}

/// Fuses a product used once into the sum or difference that reads it (`a·b + c` as one
/// `MulAdd`, …): fewer instructions to dispatch, the same two roundings, so the same bits.
#[allow(clippy::type_complexity)]
fn fuse(
    code: Vec<(Op, [Ref; 3])>,
    origins: Vec<(usize, usize)>,
    results: Vec<Ref>,
) -> (Vec<(Op, [Ref; 3])>, Vec<(usize, usize)>, Vec<Ref>) {
    let mut uses = vec![0usize; code.len()];
    for r in code.iter().flat_map(|(op, args)| args[..arity(*op)].to_vec()).chain(results.iter().copied()) {
        if let Ref::Temporary(k) = r {
            uses[k as usize] += 1;
        }
    }
    let product = |r: Ref| match r {
        Ref::Temporary(k) if uses[k as usize] == 1 && code[k as usize].0 == Op::Mul => {
            Some(code[k as usize].1)
        }
        _ => None,
    };
    let mut fused = code.clone();
    let mut dead = vec![false; code.len()];
    for (k, (op, [a, b, _])) in code.iter().enumerate() {
        let replaced = match (op, product(*a), product(*b)) {
            (Op::Add, Some([x, y, _]), _) => Some((Op::MulAdd, [x, y, *b], *a)),
            (Op::Sub, Some([x, y, _]), _) => Some((Op::MulSub, [x, y, *b], *a)),
            (Op::Add, None, Some([x, y, _])) => Some((Op::AddMul, [*a, x, y], *b)),
            (Op::Sub, None, Some([x, y, _])) => Some((Op::SubMul, [*a, x, y], *b)),
            _ => None,
        };
        if let Some((op, args, Ref::Temporary(m))) = replaced {
            fused[k] = (op, args);
            dead[m as usize] = true;
        }
    }
    // Renumber the temporaries that remain.
    let mut new_index = vec![0u32; code.len()];
    let mut next = 0;
    for (k, d) in dead.iter().enumerate() {
        new_index[k] = next;
        if !d {
            next += 1;
        }
    }
    let renumber = |r: Ref| match r {
        Ref::Temporary(k) => Ref::Temporary(new_index[k as usize]),
        other => other,
    };
    let kept: Vec<usize> = (0..code.len()).filter(|k| !dead[*k]).collect();
    (
        kept.iter().map(|k| (fused[*k].0, fused[*k].1.map(renumber))).collect(),
        kept.iter().map(|k| origins[*k]).collect(),
        results.into_iter().map(renumber).collect(),
    )
}

/// How many operands `op` reads.
fn arity(op: Op) -> usize {
    match op {
        Op::Neg | Op::Sin | Op::Cos | Op::Tan | Op::Asin | Op::Acos | Op::Atan | Op::Sinh
        | Op::Cosh | Op::Tanh | Op::Exp | Op::Ln | Op::Log10 | Op::Sqrt | Op::Abs | Op::Sign
        | Op::Sat => 1,
        Op::Clamp | Op::If | Op::MulAdd | Op::MulSub | Op::AddMul | Op::SubMul => 3,
        _ => 2,
    }
}

/// The folded value when every argument is a constant, else an instruction.
fn folded_or(b: &mut Builder, op: Op, args: &[Value], origin: (usize, usize)) -> Value {
    let known: Vec<f64> = args
        .iter()
        .filter_map(|v| match v {
            Value::Known(c) => Some(*c),
            Value::At(_) => None,
        })
        .collect();
    if known.len() == args.len() {
        let at = |k: usize| known.get(k).copied().unwrap_or(known[0]);
        return Value::Known(apply(op, at(0), at(1), at(2)));
    }
    b.instruction(op, args, origin)
}

#[cfg(test)]
mod tests {
    use super::super::syntax::parse;
    use super::*;

    fn scope() -> Scope {
        Scope {
            names: vec![
                ("m".into(), Symbol::Constant(2.0)),
                ("g".into(), Symbol::Constant(9.81)),
                ("x".into(), Symbol::State(0)),
                ("v".into(), Symbol::State(1)),
                ("u".into(), Symbol::Input(0)),
                ("t".into(), Symbol::Time),
            ],
            refused: vec![("w".into(), "outputs cannot read disturbances".into())],
        }
    }

    fn run(texts: &[&str]) -> Result<(Program, Vec<f64>), CompileError> {
        let trees: Vec<Tree> = texts.iter().map(|t| parse(t).unwrap()).collect();
        compile(&trees, &scope(), [2, 1, 0])
    }

    #[test]
    fn constants_fold_and_repeats_merge() {
        let (p, pool) = run(&["m*g*sin(x) + m*g*sin(x)", "sin(x)"]).unwrap();
        // sin(x), the product with the folded m*g, the sum: three instructions.
        assert_eq!(p.code.len(), 3);
        assert_eq!(pool, vec![2.0 * 9.81]);
        let mut out = [0.0; 2];
        p.eval(&pool, 0.0, &[0.5, 0.0], &[0.0], &[], &mut out);
        let s = slidemode_core::math::sin(0.5);
        assert_eq!(out, [19.62 * s + 19.62 * s, s]);
    }

    #[test]
    fn errors_name_the_expression_and_column() {
        let e = run(&["v", "(u - kk*x)/m"]).unwrap_err();
        assert_eq!((e.expression, e.column), (1, 6));
        assert!(e.message.contains("known: m, g, x, v, u, t"), "{}", e.message);
        let e = run(&["x + w"]).unwrap_err();
        assert!(e.message.contains("disturbances"), "{}", e.message);
        let e = run(&["x/(m - 2)"]).unwrap_err();
        assert!(e.message.contains("division by zero"), "{}", e.message);
        let e = run(&["x + exp(m*1000)"]).unwrap_err();
        assert!(e.message.contains("inf") && e.column == 5, "{e:?}");
        assert_eq!(run(&["x/0"]).unwrap_err().column, 2);
        assert!(run(&["ln(m - 2) + x"]).unwrap_err().message.contains("-inf"));
    }

    #[test]
    fn a_condition_on_constants_picks_its_branch_when_built() {
        let (p, _) = run(&["if(m > 1, x, v)"]).unwrap();
        assert!(p.code.is_empty());
        assert_eq!(p.results, vec![1]);
    }
}
