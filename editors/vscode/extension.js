// Starts `shadetree lsp` for .shade files. Install: `npm install` in this folder, then
// `code --install-extension` on a package made with `npx @vscode/vsce package`, or open the
// folder in VS Code and press F5 (see editors/README.md).
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("shadetree");
  const args = ["lsp"];
  for (const dir of config.get("allowPaths", [])) {
    args.push("--allow-path", dir);
  }
  const server = { command: config.get("path", "shadetree"), args };
  client = new LanguageClient(
    "shadetree",
    "shadetree",
    { run: server, debug: server },
    {
      documentSelector: [
        { scheme: "file", language: "shade" },
        { scheme: "untitled", language: "shade" },
      ],
    }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
