//! The URScript that `ursim` runs, as a tree: a program of statements and threads.

/// A unary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-x`.
    Neg,
    /// `not x`.
    Not,
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `>`.
    Gt,
    /// `>=`.
    Ge,
    /// `and`.
    And,
    /// `or`.
    Or,
}

/// An expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number.
    Number(f64),
    /// `True` or `False`.
    Bool(bool),
    /// A string literal.
    Str(String),
    /// A variable.
    Name(String),
    /// `[a, b, ...]`, or a pose `p[x, y, z, rx, ry, rz]`.
    List {
        /// Written `p[...]`.
        pose: bool,
        /// The items.
        items: Vec<Expr>,
    },
    /// A function call.
    Call(Call),
    /// A unary operation.
    Unary(UnaryOp, Box<Expr>),
    /// A binary operation.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
}

/// A call: a name and its arguments, positional then named.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The function.
    pub name: String,
    /// The arguments in order.
    pub args: Vec<Arg>,
}

/// One argument of a call.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// `name=` for a named argument.
    pub name: Option<String>,
    /// The value.
    pub value: Expr,
}

/// A statement with its 1-based line.
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// The line it starts on.
    pub line: usize,
    /// What it does.
    pub kind: StmtKind,
}

/// What a statement does.
#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    /// `name = value`; `global name = value` assigns the program's variable.
    Assign {
        /// Declared `global`.
        global: bool,
        /// The variable.
        name: String,
        /// Its new value.
        value: Expr,
    },
    /// A call for its effect (`movel(...)`, `sync()`).
    Call(Call),
    /// `[handle =] run thread()`.
    Run {
        /// The variable that gets the thread's handle.
        handle: Option<String>,
        /// The thread.
        thread: String,
    },
    /// `kill handle`.
    Kill(String),
    /// `while cond:` ... `end`.
    While {
        /// The condition.
        cond: Expr,
        /// The body.
        body: Vec<Stmt>,
    },
    /// `if cond:` ... [`elif`/`else:` ...] `end`.
    If {
        /// The condition.
        cond: Expr,
        /// When it holds.
        then: Vec<Stmt>,
        /// Otherwise (an `elif` is an `if` here).
        otherwise: Vec<Stmt>,
    },
    /// `halt`: ends the program.
    Halt,
}

/// A `thread name():` ... `end` block.
#[derive(Clone, Debug, PartialEq)]
pub struct ThreadDef {
    /// Its name.
    pub name: String,
    /// Its body.
    pub body: Vec<Stmt>,
}

/// A program: `def name():` with threads and statements, `end`.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Its name.
    pub name: String,
    /// Its threads, in declaration order.
    pub threads: Vec<ThreadDef>,
    /// The main thread's statements.
    pub body: Vec<Stmt>,
}

impl Program {
    /// Every call in the program (threads first, then the main body), in order, nested
    /// statements included: what a reader of the program checks.
    pub fn calls(&self) -> Vec<&Call> {
        fn walk<'a>(body: &'a [Stmt], out: &mut Vec<&'a Call>) {
            for s in body {
                match &s.kind {
                    StmtKind::Call(c) => out.push(c),
                    StmtKind::While { body, .. } => walk(body, out),
                    StmtKind::If {
                        then, otherwise, ..
                    } => {
                        walk(then, out);
                        walk(otherwise, out);
                    }
                    _ => {}
                }
            }
        }
        let mut out = Vec::new();
        for t in &self.threads {
            walk(&t.body, &mut out);
        }
        walk(&self.body, &mut out);
        out
    }
}
